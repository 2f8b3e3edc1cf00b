-- test_modal_truncation.lua: Model:modal's truncation check from Lua (core check:
-- tests/c/test_modal_truncation.c).  A simply supported Euler-Bernoulli beam with a point
-- load: with one mode the captured share of the static flexibility is the closed form
-- 96/pi^4 = 0.98555 at midspan (no warning) and
--   2 sin^2(pi a/L) / pi^4 / (a^2 b^2 / (3 L^4)) = 0.72616 at a = L/10 (a warning naming the fix);
-- static corrections at the loaded node give 1.  A track builder's "rail" set is checked
-- without any load; check = false and a shifted solve give no check; the warning reaches
-- stderr in a fresh process.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

local L, N = 10, 100
local function beam(a)
  local m = ballast.model()
  m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
  m:section{ name = "flat", A = 0.3 * 0.05, Iyy = 0.3 * 0.05 ^ 3 / 12, Izz = 0.05 * 0.3 ^ 3 / 12,
             J = 1e-6, k = 0, orient = { 0, 1, 0 } }
  local all = m:beam{ from = { 0, 0, 0 }, to = { L, 0, 0 }, n = N, section = "flat", material = "steel" }
  m:fix{ nodes = all, dof = "uy,rx,rz" }                     -- planar bending
  m:fix{ nodes = m:select{ near = { 0, 0, 0 } }, dof = "ux,uz" }
  m:fix{ nodes = m:select{ near = { L, 0, 0 } }, dof = "uz" }
  local load = m:select{ near = { a, 0, 0 } }
  m:load{ nodes = load, force = { 0, 0, -1e5 } }
  return m, load
end
local function share(a)
  local b, s = L - a, math.sin(math.pi * a / L)
  return 2 * L ^ 3 * s * s / math.pi ^ 4 / (a * a * b * b / (3 * L))
end

local m = beam(L / 2)
local md = m:modal{ count = 1 }
local t = md.truncation
T.near(t.loads.captured, 96 / math.pi ^ 4, 1e-4, "midspan, one mode: 96/pi^4")
T.near(t.captured, t.loads.captured, 0, "worst = the only pattern")
T.check(t.rail == nil and t.warning == nil, "no rail set, no warning above 95 %")
T.near(t.loads.modal, t.loads.captured * t.loads.static, 1e-12, "modal = captured x static")

local m2, load2 = beam(L / 10)
local t2 = m2:modal{ count = 1 }.truncation
T.near(t2.loads.captured, share(L / 10), 1e-4, "a = L/10, one mode")
T.check(t2.warning and t2.warning:find("72%.6 %%") and t2.warning:find("under the model's loads")
        and t2.warning:find("enrich"), "warning names the share, the loads and the fix: " .. tostring(t2.warning))
local t3 = m2:modal{ count = 1, enrich = { nodes = load2 } }.truncation
T.near(t3.captured, 1, 1e-9, "static correction at the loaded node: 100 %")
T.check(t3.warning == nil, "no warning with the correction")
T.check(m2:modal{ count = 1, check = false }.truncation == nil, "check = false")
T.check(m2:modal{ count = 2, shift = -10 }.truncation == nil, "shifted solve: no static flexibility")
T.raises(function() m2:modal{ count = 1, check = 1 } end, "check", "check must be a boolean")

-- a track: the rail set, no loads
local tm = track.ballasted{ resolution = 0.3 }
local tt = tm:modal{ count = 10 }.truncation
T.check(tt.loads == nil and tt.rail and tt.rail.nodes >= 10, "rail patterns sampled")
T.check(tt.rail.captured <= tt.rail.mean and tt.rail.mean < 0.5, "10 soil modes miss the rail flexibility")
T.check(tt.warning and tt.warning:find("at rail node " .. tt.rail.node .. " %(uz%)"), "warning names the rail node")
local te = tm:modal{ count = 10, enrich = { nodes = tm:select{ set = "rail" } } }.truncation
T.near(te.rail.captured, 1, 1e-9, "static corrections at the rail: 100 %")

-- the loads pattern against an independent evaluation: c_s = f . u from Model:solve_static,
-- c_m = sum_j (phi_j . f)^2 / lambda_j from the shapes (axle load above the middle sleeper)
do
  local lm, lay = track.ballasted{ resolution = 0.3 }
  local a = track.probe.rail_above_sleeper(lm, 6)
  local b = track.probe.rail_above_sleeper(lm, 6, "left")
  lm:load{ nodes = { a, b }, force = { 0, 0, -1e5 } }
  local md = lm:modal{ count = 12 }
  local r = lm:solve_static()
  local cs = -1e5 * (select(3, r:u(a)) + select(3, r:u(b)))
  local cm = 0
  for j = 1, md.count do
    local g = -1e5 * (select(3, md:shape(j, a)) + select(3, md:shape(j, b)))
    cm = cm + g * g / md.lambda[j]
  end
  T.near(md.truncation.loads.static, cs, 1e-9, "c_s = f . u_static")
  T.near(md.truncation.loads.modal, cm, 1e-9, "c_m from the shapes")
  T.near(md.truncation.loads.captured, cm / cs, 1e-9, "captured share of the axle load")
  T.check(md.truncation.loads.captured < 0.95, "12 modes miss it: " .. md.truncation.loads.captured)
end

-- the warning goes to stderr
local script = T.tmp("trunc_warn.lua")
local f = assert(io.open(script, "w"))
f:write([[local track = require "ballast.track"
track.ballasted{ resolution = 0.3 }:modal{ count = 4 }
]])
f:close()
local p = assert(io.popen(os.getenv("BALLAST_BIN") .. " -q " .. script .. " 2>&1 >/dev/null"))
local err = p:read("a")
p:close()
T.check(err:find("Model:modal: warning: the 4 modes") and err:find("static flexibility"), "stderr: " .. err)
T.done()
