-- test_sim_track.lua: a constant vertical force P = 100 kN running at 10 m/s along the right
-- rail of a small verification track (track.ballasted, 5 sleepers, coarse continuum, 4 rail
-- elements per bay), undamped.  Reference: the direct full-FE Newmark run of the same model
-- (method = "direct": average acceleration on the assembled K, M, one sparse factorization;
-- no modes).  The modal runs (ballast.simulation with Model:modal bases) must converge to it:
--  * eigenmodes alone converge very slowly at the rail: the rail on its stiff pads responds
--    through modes far above the first hundreds (measured 87 / 79 / 68 % peak error with
--    10 / 50 / 200 modes, 48 % with 600 of the 2 540 DOF) -- the seed's need for 300+ modes;
--  * a few modes plus the static corrections of the rail DOF (enrich: one unit load per rail
--    node, uz) give the quasi-static flexibility exactly and the dynamics from the few modes:
--    within 2 % of the direct run (measured 0.4 % with 10 modes + 15 corrections).
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

local m, lay = track.ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } }
local rn = lay.rails.right.nodes
local mid = rn[(#rn + 1) // 2]
local P, v = 1e5, 10
local function params(extra)
  local t = { model = m, layout = lay, loads = { { path = "right", force = {0, 0, -P}, speed = v } },
              probes = { mid = { node = mid } }, t_end = lay.length / v, dt = 2e-4, every = 1e-3,
              progress = false }
  for k, x in pairs(extra) do t[k] = x end
  return t
end
local hd = ballast.simulation(params{ method = "direct", damping = false }):run()
T.check(#hd.t > 100, "direct run sampled")
local peak = 0
for i = 1, #hd.t do peak = math.max(peak, math.abs(hd.probes.mid.uz[i])) end
T.check(peak > 1e-4 and peak < 1e-2, "direct run: a rail deflection of a fraction of a mm")

local function err(h)
  T.eq(#h.t, #hd.t, "same sampling as the direct run")
  local e = 0
  for i = 1, #hd.t do e = math.max(e, math.abs(h.probes.mid.uz[i] - hd.probes.mid.uz[i])) end
  return e / peak
end

local errs = {}
for _, n in ipairs{ 10, 50, 200 } do
  local modes = m:modal{ count = n, check = false }
  errs[n] = err(ballast.simulation(params{ modes = modes }):run())
  print(string.format("%3d eigenmodes:                        peak error %5.1f %%", n, 100 * errs[n]))
end
T.check(errs[10] > errs[50] and errs[50] > errs[200], "more eigenmodes converge (slowly)")
T.check(errs[200] > 0.2, "200 eigenmodes still miss the rail's local flexibility")

local en = m:modal{ count = 10, check = false, enrich = { nodes = rn, dofs = { "uz" } } }
local e10 = err(ballast.simulation(params{ modes = en }):run())
print(string.format(" 10 eigenmodes + %d static corrections: peak error %5.2f %%", en.nenrich, 100 * e10))
T.check(e10 < 0.02, "few modes + static corrections match the full-FE Newmark run within 2 %")
T.check(e10 < 0.1 * errs[200], "static corrections beat 200 eigenmodes by far")
T.done()
