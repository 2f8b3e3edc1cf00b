-- test_bridge.lua: bridge.approach (seed Ch. 4, Tables III-IV, Appendix A): node counts and
-- part masses against hand calculations from the parameters, the inclined slab's
-- geometry, no mechanisms, the static trend of the slabs, the probes, bad parameters.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local track = require "ballast.track"
local bridge = require "ballast.bridge"

local RES = 0.3
local L, span, W, dw, abw = 30, 12, 6.65, 5.84, 7.3
local T0, A = -0.135, -0.735
local B = A - 0.25
local D = B - 4.82
local E = D - 1.5
local F = E - 2.0
local trap = (1.46 + 2.16) * 0.6

local models = {}
for _, slab in ipairs{ "none", "rectangular", "inclined" } do
  local m, lay = bridge.approach{ slab = slab, resolution = RES }
  models[slab] = { m = m, lay = lay }
  local c = lay.cells
  local dx = 0.6 / c.per_bay
  local nx = math.floor(L / dx + 0.5)
  -- the soil grid's y lines, read off the bottom plane at x = 0
  local ys, nout = {}, 0
  for _, i in ipairs(m:select{ set = "bottom", plane = { point = { 0, 0, 0 }, normal = { 1, 0, 0 } } }:list()) do
    local _, y = m:node(i)
    ys[#ys + 1] = y
    if y > dw / 2 + 1e-9 then nout = nout + 1 end
  end
  local ny = #ys - 1
  local nz = c.subballast + c.wedge + c.stem + c.footing + c.bottom
  local nsp = math.floor(span / dx + 0.5)
  local ny_ball = 2 * (c.shoulder + c.seat) + c.mid
  local n_soil = (nx + 1) * (ny + 1) * (nz + 1)
      - (nsp - 1) * (c.wedge + c.stem - 1) * (ny + 1)         -- open below the deck
      - (nsp - 1) * (c.subballast + 1) * 2 * nout             -- beside the deck
  local n_ballast = (nx + 1) * (ny_ball + 1) * c.ballast
  local n_rail = 2 * (50 * c.rail_per_bay + 1 + 2)
  T.eq(m.nnodes, n_soil + n_ballast + n_rail, slab .. ": node count")
  T.eq(m:count("spring"), 51 * 2 * 3, slab .. ": pads at 51 sleepers")
  T.eq(#lay.sleeper_x, 51, slab .. ": 51 sleepers every 0.6 m")
  T.eq(m:count("beam"), 2 * (50 * c.rail_per_bay + 2) + 51 * (2 * c.seat + c.mid) + 5 * nsp, slab .. ": beam count")
  -- masses (Table IV densities)
  T.near(m:mass_of("ballast"), 1300 * trap * L, 1e-10, slab .. ": ballast mass")
  T.near(m:mass_of("deck"), 2500 * dw * 0.25 * span, 1e-10, slab .. ": deck mass")
  T.near(m:mass_of("beam"), 5 * 2500 * 0.3 * 0.75 * span, 1e-10, slab .. ": five beams 0.3 x 0.75 x 12 m")
  local v_ab = 2 * 0.6 * abw * 4.82 + 2 * (2.4 + 0.6 + 1.8) * abw * 1.5
  T.near(m:mass_of("abutment"), 2500 * v_ab, 1e-10, slab .. ": abutments (stems + footings)")
  local v_slab = 0
  if slab == "rectangular" then v_slab = 6 * 2.6 * 0.25 end
  if slab == "inclined" then v_slab = 2.6 * (6 * 0.25 + 0.5 * 5.4 * (1.2 - 0.25)) end
  T.near(m:mass_of("slab") + 1, 2500 * v_slab + 1, 1e-10, slab .. ": slab mass")
  local v_soil = L * 2 * W * (A - F) - span * 2 * W * (B - D) - span * (2 * W - dw) * (A - B)
      - span * dw * (A - B) - v_ab - v_slab
  T.near(m:mass_of("subballast") + m:mass_of("subgrade"), 1850 * v_soil, 1e-10, slab .. ": subballast + subgrade")
  if slab ~= "inclined" then
    T.near(m:mass_of("subballast"), 1850 * ((L - span) * 2 * W * 0.25 - v_slab), 1e-10, slab .. ": subballast")
  end
  T.check(m:mass_of("rail") > 0 and math.abs(m:mass_of("rail") - 2 * 7700 * 64.5e-4 * L) < 1e-6, slab .. ": rail mass")
  -- no rigid-body modes: the static solve runs the check
  local a, b = track.probe.mid_slab(m), track.probe.mid_slab(m, "left")
  m:load{ nodes = { a, b }, force = { 0, 0, -100e3 } }
  local r = m:solve_static()
  local _, _, fz = r:total_reaction()
  T.near(fz, 200e3, 1e-9, slab .. ": reactions balance the load")
  models[slab].w_mid = -select(3, r:u(a))
  models[slab].w_last = -select(3, r:u(track.probe.last_sleeper_before_abutment(m)))
end

-- the slabs stiffen the approach: mid-slab deflection none > rectangular > inclined
local wn, wr, wi = models.none.w_mid, models.rectangular.w_mid, models.inclined.w_mid
io.write(string.format("mid-slab static deflection [mm]: none %.4f, rectangular %.4f (%+.0f%%), inclined %.4f (%+.0f%%)\n",
  wn * 1e3, wr * 1e3, 100 * (wr / wn - 1), wi * 1e3, 100 * (wi / wn - 1)))
T.check(wn > wr and wr > wi, "mid-slab deflection decreases none > rectangular > inclined")

-- ---- the span: deck on five beams between the clamped and the simply supported beam -----
-- Composite section: five 0.3 x 0.75 m beams with their axes on the deck bottom, deck
-- 5.84 x 0.25 m (E = 31 GPa both): EI = EI_b + EI_d + E (A_b A_d / (A_b + A_d)) d^2, d = 0.125 m.
-- Axle 2 x 100 kN at mid-span: clamped w = P L^3 / (192 EI), simply supported P L^3 / (48 EI).
do
  local Eb, Ab, Ib = 31e9, 5 * 0.3 * 0.75, 5 * 0.3 * 0.75 ^ 3 / 12
  local Ad, Id = 5.84 * 0.25, 5.84 * 0.25 ^ 3 / 12
  local EI = Eb * (Ib + Id + Ab * Ad / (Ab + Ad) * 0.125 ^ 2)
  local P3 = 200e3 * span ^ 3
  local w_cl, w_ss = P3 / (192 * EI), P3 / (48 * EI)
  local mb = bridge.approach{ resolution = RES }
  mb:load{ nodes = { (track.probe.mid_bridge(mb)), (track.probe.mid_bridge(mb, "left")) }, force = { 0, 0, -100e3 } }
  local rb = mb:solve_static()
  local wd = -select(3, rb:u(mb:select{ near = { 18, 0, B } }[1]))
  io.write(string.format("deck mid-span deflection %.3f mm; clamped %.3f, simply supported %.3f mm\n",
    wd * 1e3, w_cl * 1e3, w_ss * 1e3))
  T.check(wd > w_cl and wd < w_ss, "deck deflection between the clamped and simply supported composite beam")
end

-- ---- inclined slab geometry -----------------------------------------------------------------
local m, lay = models.inclined.m, models.inclined.lay
T.near(lay.slab_x[1], 6, 1e-12, "slab starts 6 m before the bridge")
T.near(lay.slab_x[2], 12, 1e-12, "slab ends at the bridge")
local slab = m:select{ part = "slab" }
local function zrange(x)
  local lo, hi = math.huge, -math.huge
  for _, i in ipairs((slab * m:select{ plane = { point = { x, 0, 0 }, normal = { 1, 0, 0 } } }):list()) do
    local _, _, z = m:node(i)
    lo, hi = math.min(lo, z), math.max(hi, z)
  end
  return hi - lo, lo, hi
end
local t_start, _, top_start = zrange(6)
local t_face = zrange(lay.abutment[1])
local t_mid = zrange(6 + 0.6 * 4)
T.near(t_start, 0.25, 1e-9, "slab thickness at its start 0.25 m")
T.near(t_face, 1.2, 1e-9, "slab thickness at the abutment 1.2 m")
T.near(t_mid, 0.25 + (1.2 - 0.25) * 2.4 / 5.4, 1e-9, "thickness linear along the wedge")
T.near(top_start, A, 1e-12, "slab top at the ballast bottom")
local slab_top = slab * m:select{ plane = { point = { 0, 0, A }, normal = { 0, 0, 1 } } }
T.eq(#(slab_top * m:select{ part = "ballast" }), #slab_top, "the slab's top nodes are ballast nodes (under the ballast)")
local seat = slab * m:select{ part = "abutment" }
local ok, ntop = #seat > 0, 0
for _, i in ipairs(seat:list()) do
  local x, _, z = m:node(i)
  local on_top = math.abs(z - B) < 1e-9 and x > lay.abutment[1] - 1e-9 and x < lay.abutment[2] + 1e-9
  local on_face = math.abs(x - lay.abutment[1]) < 1e-9 and z < B + 1e-9 and z > A - 1.2 - 1e-9
  if not (on_top or on_face) then ok = false end
  if on_top then ntop = ntop + 1 end
end
T.check(ok, "slab and abutment share nodes only on the stem top and the stem face")
local nslab_y = 2 * lay.cells.seat + lay.cells.mid + 1
T.eq(ntop, (lay.cells.per_bay + 1) * nslab_y, "the slab's end rests on the stem top over the stem thickness")
T.eq(#seat - ntop, lay.cells.wedge * nslab_y, "the wedge bears on the stem face down to 1.2 m")
local face = slab * m:select{ part = "abutment", plane = { point = { lay.abutment[1], 0, 0 }, normal = { 1, 0, 0 } } }
T.check(#face > 0, "the wedge bears on the stem face")

-- ---- mechanisms: beam twist ------------------------------------------------------------------
-- without the twist constraints each sleeper and each concrete beam twists freely (the
-- default fixes exactly those DOFs; the solves above passed the rigid-body check)
local short = { resolution = RES, approach = 6, span = 6, after = 3, slab = "inclined", slab_spec = { length = 3 } }
local function with(t) local r = {} for k, v in pairs(short) do r[k] = v end for k, v in pairs(t) do r[k] = v end return r end
local m5, l5 = bridge.approach(with{ fix_sleeper_twist = false, fix_beam_twist = false })
T.eq(#l5.sleeper_x, 26, "short bridge: 26 sleepers")
T.raises(function() m5:solve_static() end, "31 rigid%-body modes", "26 sleeper + 5 beam twist modes")
local m6 = bridge.approach(with{ beam_solid = "curl", fix_sleeper_twist = false, fix_beam_twist = false })
T.check(pcall(m6.solve_static, m6), "the curl junction holds the twists too")

-- boundary conditions as seed 4.1.2 (short bridge, gravity): reactions only where the seed
-- constrains - bottom (all), sides (normal), ends (longitudinal), rail ends (all)
local mg, lg = bridge.approach(short)
mg:gravity{ 0, 0, -9.81 }
local rg = mg:solve_static()
local _, _, fzg = rg:total_reaction()
T.near(fzg, mg.total_mass * 9.81, 1e-9, "short bridge: reactions carry the weight")
local stray = 0
for i = 1, mg.nnodes, 7 do
  local x, y, z = mg:node(i)
  local rx, ry, rz = rg:reaction(i)
  local on_end = math.abs(x) < 1e-9 or math.abs(x - lg.length) < 1e-9
  local on_side = math.abs(math.abs(y) - lg.halfwidth) < 1e-9
  local on_bot = math.abs(z - lg.bottom) < 1e-9
  local rigid = x < -1e-9 or x > lg.length + 1e-9
  if not (on_bot or rigid) then
    if (rx ~= 0 and not on_end) or (ry ~= 0 and not on_side) or (rz ~= 0 and not (on_end and math.abs(y - lg.rails.right.y) < 1e-9 or on_end and math.abs(y - lg.rails.left.y) < 1e-9)) then
      stray = stray + 1
    end
  end
end
T.eq(stray, 0, "short bridge: no reaction at an unconstrained DOF")

-- ---- probes ---------------------------------------------------------------------------------
local function px(name) return select(2, track.probe[name](models.inclined.m)) end
T.near(px("last_sleeper_before_abutment"), 10.8, 1e-9, "last sleeper before the abutment face (11.4)")
T.near(px("first_sleeper_on_abutment"), 11.4, 1e-9, "first sleeper on the abutment")
T.near(px("mid_slab"), 9.0, 1e-9, "mid slab")
T.near(px("mid_bridge"), 18.0, 1e-9, "mid bridge")
T.near(px("slab_start"), 6.0, 1e-9, "first sleeper of the slab")
T.check(px("last_rail_node_before_abutment") < 11.4 and px("first_rail_node_on_abutment") >= 11.4 - 1e-9,
        "rail nodes either side of the abutment face")
T.check(bridge.probe == track.probe, "bridge.probe is track.probe")

-- ---- the default model has the seed's size -------------------------------------------------
local big = bridge.approach{ slab = "inclined" }
T.near(big.nnodes, 65522, 0.03, "default resolution: nodes within 3 % of the seed's 65 522")

-- ---- bad parameters ----------------------------------------------------------------------------
local function bad(p, pat, what)
  local e = T.raises(function() bridge.approach(p) end, pat, what)
  if e then T.check(e:find("test_bridge.lua:%d+:") ~= nil, what .. ": error at the caller's line: " .. e) end
end
bad({ slab = "wedge" }, "field 'slab' must be \"none\", \"rectangular\" or \"inclined\"", "unknown slab type")
bad({ slab = "inclined", slab_spec = { length = 13 } }, "'slab_spec.length' = 13 is longer than the approach 12",
    "slab longer than the approach")
bad({ span = -12 }, "field 'span' must be > 0", "negative span")
bad({ approach = -1 }, "field 'approach' must be > 0", "negative approach")
bad({ spacing = 40 }, "spacing", "spacing larger than the track")
bad({ slab_spec = { length = 5.9 } }, "not a multiple of the element length", "slab start off the grid")
bad({ beams = { y = { -2.92, 1.0 } } }, "'beams.y'%[2%] = 1 is not on a deck mesh line", "beam off the deck lines")
bad({ slab_spec = { thickness_end = 0.2 } }, "thickness_end", "slab thinner at the abutment than at its start")
bad({ deck = { width = 3 } }, "deck.width", "deck narrower than the ballast")
bad({ slab = "inclined", slab_spec = { length = 0.6 } }, "must exceed 'abutment.stem'", "inclined slab too short")
bad({ abutment = { stem = -0.6 } }, "abutment.stem", "negative stem")
bad({ abutment = { toe = 7 } }, "footings overlap", "footings overlap")
bad({ colour = "red" }, "unknown parameter 'colour'", "unknown key")
bad({ slab_spec = { lenght = 6 } }, "unknown parameter 'lenght'", "typo in a nested key")

T.done()
