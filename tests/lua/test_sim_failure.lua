-- test_sim_failure.lua: a coupled run that fails keeps its results (issue 18).  A Table II
-- wheelset rolls at 30 m/s towards the end of a small verification track; beyond the rails
-- the run stops with an error naming the time and the place, and sim:history() still holds
-- every sample up to the failure (finite, the wheelset's x growing as x0 + v t), which
-- write_csv writes (atomic: no temporary file).  The same in the C core: tests/c/test_numfault.c.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"
local tmp = os.getenv("BALLAST_TEST_TMP") or "."

local m, lay = track.ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } }
local modes = m:modal{ count = 10, check = false }
local x0, v = 0.5, 30
local sim = ballast.simulation{ model = m, modes = modes, layout = lay,
  wheelsets = { { x0 = x0, speed = v, axle_load = 1e5 } }, t_end = 1.0, every = 1e-3,
  progress = false }
local ok, err = pcall(sim.run, sim)
print("error: " .. tostring(err))
T.check(not ok, "running off the rails stops the run")
T.check(tostring(err):find("Simulation:run", 1, true), "the error names the call")
T.check(tostring(err):find("t = ", 1, true), "the error names the time")
T.check(tostring(err):find("x = ", 1, true), "the error names the place")
local h = sim:history()
local n = #h.t
print(string.format("history kept: %d rows, the last at t = %.4f s, x = %.3f m", n, h.t[n],
                    h.wheelsets[1].x[n]))
T.check(n > 10, "the rows up to the failure are kept")
T.check(h.t[n] < 1.0, "the history stops at the failure, before t_end")
local finite = true
for i = 1, n do
  local x = h.wheelsets[1].x[i]
  finite = finite and x == x and math.abs(x) < 1e3
end
T.check(finite, "every kept row is finite")
T.abs(h.wheelsets[1].x[n], x0 + v * h.t[n], 1e-2, "the kept rows are the run's (x = x0 + v t)")
local csv = tmp .. "/sim_failure.csv"
os.remove(csv)
h:write_csv(csv)
local f = assert(io.open(csv))
local lines = 0
for _ in f:lines() do lines = lines + 1 end
f:close()
T.eq(lines, n + 1, "write_csv writes the kept rows (header + rows)")
T.check(not io.open(csv .. ".tmp"), "no temporary file")
os.remove(csv)
T.done()
