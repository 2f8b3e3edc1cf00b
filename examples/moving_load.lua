-- moving_load.lua: loads running over a structure with ballast.simulation.
--
-- 1. A 20 m simply supported steel beam crossed at 30 m/s by a 50 kN force, a 5 t moving mass
--    (its weight, 49 kN, and its inertia on the beam) and a 5 t vehicle on a 3 Hz suspension
--    (moving oscillator, 10 % damping).  The plot shows the mid-span deflection of the three
--    against the static deflection P L^3/(48 EI) the load would cause standing at mid-span:
--    the dynamic amplification of the moving load (Fryba 1972: the closed-form series this
--    run matches to 0.06 %, tests/c/test_sim_fryba.c).
-- 2. The same force on the right rail of a small verification track (seed Table I), with a few
--    modes plus the static corrections of the rail nodes (what makes a modal track model
--    converge, docs/theory/sim.md §5), against the direct full-FE Newmark run of the model.
-- Writes moving_load_beam.csv/.png and moving_load_track.csv/.png.
--   ballast examples/moving_load.lua [output-dir]            (default ballast-out/)
-- BALLAST_SMALL=1: coarser and shorter (the example test).
local ballast = require "ballast"
local track = require "ballast.track"
local outdir = arg and arg[1] or os.getenv("BALLAST_OUT") or "ballast-out"
os.execute("mkdir -p '" .. outdir .. "'")
local small = os.getenv("BALLAST_SMALL") == "1"

-- 1. simply supported beam -----------------------------------------------------------------
local L, h, E, rho = 20.0, 0.3, 210e9, 7850
local m = ballast.model()
m:material{ name = "steel", E = E, nu = 0.3, rho = rho }
m:section{ name = "sq", rectangle = { h, h } }
local nel = small and 20 or 40
m:beam{ from = { 0, 0, 0 }, to = { L, 0, 0 }, n = nel, section = "sq", material = "steel" }
m:fix{ nodes = m:select{ near = { 0, 0, 0 } }, dof = "ux,uy,uz,rx" }
m:fix{ nodes = m:select{ near = { L, 0, 0 } }, dof = "uy,uz,rx" }
local modes = m:modal{ count = small and 12 or 24, damping = 0.02, check = false }
local path = {}
for i = 0, nel do path[#path + 1] = m:select{ near = { L * i / nel, 0, 0 } }[1] end
local mid = path[nel // 2 + 1]

local v, P, mass = 30, 5000 * 9.81, 5000
local ks = mass * (2 * math.pi * 3) ^ 2
local cases = {
  { label = "moving force 49 kN", load = { force = { 0, 0, -P } } },
  { label = "moving mass 5 t", load = { mass = mass } },
  { label = "moving oscillator 5 t, 3 Hz", load = { oscillator = { m = mass, k = ks, c = 2 * 0.1 * math.sqrt(ks * mass) } } },
}
local I = h ^ 4 / 12
local wstat = P * L ^ 3 / (48 * E * I)
local series = {}
for i, c in ipairs(cases) do
  c.load.path, c.load.speed = path, v
  local sim = ballast.simulation{ model = m, modes = modes, loads = { c.load },
    probes = { mid = { node = mid } }, distance = L, every = 2e-3 }
  local hh = sim:run()
  hh:write_csv(outdir .. "/moving_load_beam_" .. i .. ".csv")
  local x, y, peak = {}, {}, 0
  for k = 1, #hh.t do
    x[k] = hh.loads[1].x[k]
    y[k] = -1e3 * hh.probes.mid.uz[k]
    peak = math.max(peak, y[k])
  end
  print(string.format("%-30s peak mid-span deflection %.2f mm (static %.2f mm, amplification %.3f)",
                      c.label, peak, 1e3 * wstat, peak / (1e3 * wstat)))
  series[#series + 1] = { x = x, y = y, label = c.label }
end
series[#series + 1] = { x = { 0, L }, y = { 1e3 * wstat, 1e3 * wstat }, label = "static, load at mid-span", dashed = true }
ballast.plot{ series = series, xlabel = "load position [m]", ylabel = "mid-span deflection [mm]",
  title = string.format("20 m simply supported beam, loads at %g m/s", v),
  out = outdir .. "/moving_load_beam.png", csv = outdir .. "/moving_load_beam.csv" }

-- 2. verification track -------------------------------------------------------------------
local model, layout = track.ballasted{ resolution = small and 0.3 or 0.5, sleepers = small and 5 or 7,
                                       mesh = { rail_per_bay = 4 } }
local rails = {}
for _, side in ipairs{ "right", "left" } do
  for _, n in ipairs(layout.rails[side].nodes) do rails[#rails + 1] = n end
end
local tm = model:modal{ count = 10, enrich = { nodes = rails, dofs = { "uz" } }, check = false }
local rn = layout.rails.right.nodes
local probe = rn[(#rn + 1) // 2]
local run = { model = model, layout = layout, t_end = layout.length / v, dt = 1e-4, every = 5e-4,
              loads = { { path = "right", force = { 0, 0, -1e5 }, speed = v } },
              probes = { mid = { node = probe } } }
local function sim_of(extra)
  local t = {}
  for k, x in pairs(run) do t[k] = x end
  for k, x in pairs(extra) do t[k] = x end
  return ballast.simulation(t)
end
local hm = sim_of{ modes = tm }:run()
hm:write_csv(outdir .. "/moving_load_track.csv")
local hd = sim_of{ method = "direct", damping = false }:run()
local xs, ym, yd, e, p = {}, {}, {}, 0, 0
for k = 1, #hm.t do
  xs[k], ym[k], yd[k] = hm.loads[1].x[k], -1e3 * hm.probes.mid.uz[k], -1e3 * hd.probes.mid.uz[k]
  e, p = math.max(e, math.abs(ym[k] - yd[k])), math.max(p, math.abs(yd[k]))
end
print(string.format("track: %d modes + %d static corrections vs full-FE Newmark (%s): peak %.3f mm, max difference %.2f %%",
                    #tm, tm.nenrich, tostring(model):match("[%d ]+DOF"), p, 100 * e / p))
ballast.plot{ series = { { x = xs, y = yd, label = "full FE, Newmark" },
                         { x = xs, y = ym, label = string.format("%d modes + %d static corrections", #tm, tm.nenrich), dashed = true } },
  xlabel = "load position [m]", ylabel = "rail deflection at mid-track [mm]",
  title = string.format("100 kN at %g m/s on the verification track (undamped)", v),
  out = outdir .. "/moving_load_track.png" }
print("wrote " .. outdir .. "/moving_load_beam.png, moving_load_track.png and the CSV files")
