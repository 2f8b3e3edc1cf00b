-- test_sim_wheelset.lua: wheelsets in ballast.simulation (the Table II wheelset on the modal
-- rails of a small verification track through core/sim/wheeltrack*): the history fields of
-- issue 14, the static start (a wheelset at rest carries its weight + axle load, symmetric
-- wheels, and stays at rest), rolling at 20 m/s (x = x0 + v t, pitch = v t / r0 from pure
-- rolling), the energy balance of the coupled run (wheelset, suspension, Hertz, creep and the
-- track: dE + dissipated = work to 1e-3 of the work), and errors naming the field.
-- The 1 % / 2 % static checks against the FE static solve are in tests/c/test_wheeltrack_*.c.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

local m, lay = track.ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } }
local rails = {}
for _, side in ipairs{ "right", "left" } do
  for _, n in ipairs(lay.rails[side].nodes) do rails[#rails + 1] = n end
end
local modes = m:modal{ count = 20, check = false, enrich = { nodes = rails, dofs = { "uz" } } }
local mid = lay.rails.right.nodes[9]
local W = 1568 * 9.81 + 1e5

local function run(ws, t_end)
  return ballast.simulation{ model = m, modes = modes, layout = lay, wheelsets = { ws },
    t_end = t_end, every = 1e-3, progress = false, probes = { mid = { node = mid } } }:run()
end

local function balance(h)
  local e, bmax, wk = h.energy, 0, 0
  for i = 1, #h.t do
    local d = e.kinetic[i] + e.strain[i] - e.kinetic[1] - e.strain[1] + e.dissipated[i] - e.work[i]
    bmax, wk = math.max(bmax, math.abs(d)), math.max(wk, math.abs(e.work[i]))
  end
  return bmax, wk
end

-- at rest
local h = run({ x0 = 0.5, speed = 0, axle_load = 1e5 }, 0.02)
local w = h.wheelsets[1]
for _, f in ipairs{ "x", "y", "z", "roll", "yaw", "pitch" } do T.eq(#w[f], #h.t, "h.wheelsets[1]." .. f) end
for _, side in ipairs{ "right", "left" } do
  for _, f in ipairs{ "N", "Fx", "Fy", "Mz", "delta", "xi", "eta", "phi", "a", "b", "x", "y", "ncontact" } do
    T.eq(#w.contact[side][f], #h.t, "h.wheelsets[1].contact." .. side .. "." .. f)
  end
end
T.check(type(w.events) == "table", "h.wheelsets[1].events")
local Nr, Nl = w.contact.right.N[1], w.contact.left.N[1]
print(string.format("at rest: N right %.1f N, left %.1f N, W/2 = %.1f N", Nr, Nl, W / 2))
T.near(Nr, Nl, 1e-6, "symmetric wheels")
T.check(Nr + Nl >= W and Nr + Nl <= 1.03 * W, "the wheels carry the weight (normal forces, contact angle < 14 deg)")
T.check(w.contact.right.ncontact[1] >= 1 and w.contact.left.ncontact[1] >= 1, "both wheels in contact")
T.check(h.probes.mid.uz[1] < 0, "the rail is deflected at t = 0 (static start)")
T.abs(w.z[#h.t], w.z[1], 1e-6, "no drop transient")
T.near(w.contact.right.N[#h.t], Nr, 1e-3, "the load stays")
-- rolling
local v, r0 = 20, 0.46
h = run({ x0 = 0.5, speed = v, axle_load = 1e5 }, 0.04)
w = h.wheelsets[1]
local n = #h.t
T.abs(w.x[n], 0.5 + v * h.t[n], 2e-3, "x = x0 + v t")
T.near(w.pitch[n], v * h.t[n] / r0, 0.02, "pitch = v t / r0 (rolling, unwrapped)")
T.check(w.contact.right.N[n] > 0.3 * W / 2 and w.contact.left.N[n] > 0.3 * W / 2, "still on the rails")
local bmax, wk = balance(h)
print(string.format("rolling: energy balance %.3e J of work %.3e J", bmax, wk))
T.check(wk > 0 and bmax <= 1e-3 * wk, "coupled run energy balance")

-- starting on the rigid rail end (layout.params.rigid_length) and running onto the flexible rail
local near = lay.rails.right.nodes[3]
local hr = ballast.simulation{ model = m, modes = modes, layout = lay, progress = false, t_end = 0.03,
  every = 1e-3, wheelsets = { { x0 = -0.2, speed = v, axle_load = 1e5 } }, probes = { p = { node = near } } }:run()
local nr = #hr.t
T.check(math.abs(hr.probes.p.uz[1]) < 0.1 * math.abs(hr.probes.p.uz[nr]), "no deflection while on the rigid end")
T.check(hr.probes.p.uz[nr] < 0, "the flexible rail deflects once the wheel is on it")
T.check(hr.wheelsets[1].contact.right.N[nr] > 0.3 * W / 2, "still in contact after the transition")

-- errors name the field
T.raises(function() run({ x0 = 0.5, speeed = 3 }, 0.01) end, "wheelsets%[1%]: unknown parameter 'speeed'",
         "unknown wheelset key")
T.raises(function() run({ x0 = 0.5, creep = "magic" }, 0.01) end, "field 'creep' = 'magic'", "bad creep method")
T.raises(function()
  ballast.simulation{ model = m, modes = modes, wheelsets = { { x0 = 0.5 } }, t_end = 0.01 }
end, "wheelsets need both rails", "wheelsets without rails")
T.raises(function() run({ x0 = 0.5, y0 = 1.0 }, 0.01) end, "right wheel is off the rails at x = 0.5 m",
         "a wheel off the rails")
T.raises(function() run({ x0 = -50 }, 0.01) end, "outside the right rail", "a wheelset off the model")
T.done()
