-- bench/sim.lua -- coupled-run benchmark (issue 14): the verification track (Table I), 300
-- modes + static corrections at the rail nodes, one Table II wheelset at 30 m/s over the
-- flexible track: wall time per simulated second and contact evaluations per second; then
-- the same track under a moving 100 kN force run twice, by the modal path and as a direct
-- full-FE Newmark integration of the assembled K, M, C (the reference `method = "direct"`),
-- with the same dt: what the modal reduction saves, and how close the two answers are.
--   ./build/ballast -q bench/sim.lua [resolution] [modes]
-- The modes are cached in build/bench-sim.modes (delete it to time the modal solve too).
-- Not a test: timings on shared machines are noisy (bench/README.md).
local ballast = require "ballast"
local track = require "ballast.track"

local res = tonumber(arg and arg[1]) or 1
local nmodes = tonumber(arg and arg[2]) or 300
local model, layout = track.ballasted{ resolution = res }
print(model)
local rails = {}
for _, side in ipairs{ "right", "left" } do
  for _, n in ipairs(layout.rails[side].nodes) do rails[#rails + 1] = n end
end
local cache = string.format("build/bench-sim-%g-%d.modes", res, nmodes)
local t0 = ballast.clock()
local ok, modes = pcall(ballast.load_modes, cache, model)
if not ok then
  modes = model:modal{ count = nmodes, enrich = { nodes = rails, dofs = { "uz" } } }
  modes:save(cache)
  print(string.format("modal solve: %.1f s wall (cached in %s)", ballast.clock() - t0, cache))
end
print(modes)

local mid = (#layout.sleeper_x + 1) // 2
local probe = track.probe.rail_above_sleeper(model, mid, "right")
local rows = {}
local function row(name, wall, sim_t, extra)
  rows[#rows + 1] = string.format("| %-34s | %8.2f | %8.4f | %8.2f | %s |", name, wall, sim_t,
                                  wall / sim_t, extra)
end

-- 1. the wheelset, 6.5 m of flexible track at 30 m/s
local speed = 30
local sim = ballast.simulation{ model = model, modes = modes, layout = layout, progress = false,
                                wheelsets = { { x0 = 0, speed = speed, axle_load = 100e3 } },
                                probes = { p = { node = probe } }, distance = layout.length }
t0 = ballast.clock()
local h = sim:run()
local wall = ballast.clock() - t0
local st = sim:state()
local nsteps = math.floor(h.t[#h.t] / st.dt + 0.5)
-- two wheels, one contact evaluation each per right-hand side; the fixed-step ABM PECE
-- integrator evaluates the right-hand side twice per step (predict, correct)
local nce = nsteps * 2 * 2
row("wheelset, modal (ABM PECE)", wall, h.t[#h.t],
    string.format("dt %.2e s, %d steps, ~%.2e contact evaluations/s", st.dt, nsteps, nce / wall))

-- 2. a moving force, modal vs direct Newmark on the full model, same dt
local dt = 2e-5
local function moving(method)
  local s = ballast.simulation{ model = model, modes = method == "modal" and modes or nil,
                                layout = layout, method = method, progress = false, dt = dt,
                                loads = { { path = "right", force = { 0, 0, -100e3 }, speed = speed } },
                                probes = { p = { node = probe } }, distance = layout.length }
  local t1 = ballast.clock()
  local hh = s:run()
  return hh, ballast.clock() - t1
end
local hm, wm = moving("modal")
local hd, wd = moving("direct")
local pm, pd = 0, 0
for i = 1, #hm.t do pm = math.min(pm, hm.probes.p.uz[i]) end
for i = 1, #hd.t do pd = math.min(pd, hd.probes.p.uz[i]) end
row("moving force, modal", wm, hm.t[#hm.t], string.format("peak uz %.4f mm", -pm * 1e3))
row("moving force, direct Newmark (full K, M, C)", wd, hd.t[#hd.t],
    string.format("peak uz %.4f mm (modal/direct %.4f); modal %.1fx faster", -pd * 1e3, pm / pd, wd / wm))

print(string.format("\nverification track %s, %d modes + %d static corrections, dt as noted",
                    tostring(model):match("[%d ]+ DOF") or "", #modes.frequencies, modes.nenrich))
print("| run                                | wall [s] | sim. [s] | wall/sim | figures |")
print("| --- | --- | --- | --- | --- |")
for _, r in ipairs(rows) do print(r) end
