-- test_sim_results.lua: results of a run (issue 15) on a small verification track (5
-- sleepers, coarse continuum, 4 rail elements per bay): full-field recovery from the
-- recorded modal coordinates against independent computations.
--  * at rest: a standing 100 kN load on a rail node with the static corrections of the rail
--    nodes' uz in the basis -- the modal static start is then the exact FE static solution,
--    so h:field (u = Phi q), its stresses (one recovery of the frame), h:fields (the modal
--    stress shapes, sigma = S q) and a stress probe must equal Model:solve_static /
--    Model:stresses of the same load on an identical model (1e-8); with gravity = true the
--    total equals the static solution under self-weight + load;
--  * running: u = Phi q of the last frame against the sum over modes:shape(j, node) q_j of
--    sim:state().q (1e-12), h:fields at a node against the run's own node probe (1e-12);
--  * CSV units, the memory refusal with its parameter and the streaming writer, and an
--    animation frame: one colour range for all frames equal to the range of the recovered
--    fields, the wheel marker at the pixel predicted by the orthographic side camera.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

local function build() return track.ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } } end
local m, lay = build()
local rn = lay.rails.right.nodes
local mid = rn[(#rn + 1) // 2]
local x0 = m:node(mid) - m:node(rn[1])
local P = 1e5
local modes = m:modal{ count = 12, check = false, enrich = { nodes = rn, dofs = { "uz" } } }

-- a ballast node under the load (nearest to the point below the rail node)
local mx, my = m:node(mid)
local sim = ballast.simulation{ model = m, modes = modes, layout = lay,
  loads = { { path = "right", force = { 0, 0, -P }, speed = 0, x0 = x0 } },
  probes = { mid = { node = mid },
             b = { at = { mx, my, -0.3 }, part = "ballast", field = { "szz", "vm" } },
             bt = { at = { mx, my, -0.3 }, part = "ballast", field = "szz", total = true } },
  t_end = 0.004, dt = 2e-4, every = 1e-3, progress = false }
local h = sim:run()

-- the independent reference: the FE static solution of the same load on an identical model
local m2 = build()
m2:load{ nodes = { mid }, force = { 0, 0, -P } }
local r2 = m2:solve_static()
local s2 = m2:stresses(r2, { part = "ballast" })
local m3 = build()
m3:load{ nodes = { mid }, force = { 0, 0, -P } }
m3:gravity{ 0, 0, -9.81 }
local r3 = m3:solve_static()
local s3 = m3:stresses(r3, { part = "ballast" })

local function maxdiff(a, b, n)
  local d, s = 0, 0
  for i = 1, n do d = math.max(d, math.abs(a[i] - b[i])); s = math.max(s, math.abs(b[i])) end
  return d / s
end
local nn = m.nnodes
for _, row in ipairs{ 1, #h.t } do
  local f = h:field{ index = row, part = "ballast" }
  local u = f:displacements()
  local ref = {}
  for i = 1, nn do for d = 1, 3 do ref[3 * (i - 1) + d] = select(d, r2:u(i)) end end
  local e = maxdiff(u, ref, 3 * nn)
  print(string.format("row %d at rest: u vs FE static %.2e", row, e))
  T.check(e < 1e-8, "recovered displacements of a run at rest = FE static solution")
  for _, c in ipairs{ "szz", "sxx", "vm", "ezz" } do
    local es = maxdiff(f:field(c), s2[c], nn)
    T.check(es < 1e-8, "recovered " .. c .. " (one recovery of the frame) = FE static stresses: " .. es)
  end
end
local fs = h:fields{ fields = { "szz", "vm", "uz" }, part = "ballast" }
T.eq(#fs.t, #h.t, "h:fields: every row by default")
local es = maxdiff(fs.szz[1], s2.szz, nn)
print(string.format("stress shapes sigma = S q vs FE static szz: %.2e", es))
T.check(es < 1e-8, "stress shapes S q = FE static stress field of the load case")
T.check(maxdiff(fs.vm[1], s2.vm, nn) < 1e-8, "von Mises of S q = FE static")
-- the stress probe (a row of S, recorded during the run) at its node
local bn = nil
do
  local bd
  for i = 1, nn do
    local x, y, z = m:node(i)
    local d = (x - mx) ^ 2 + (y - my) ^ 2 + (z + 0.3) ^ 2
    if s2.count[i] > 0 and (not bd or d < bd) then bn, bd = i, d end
  end
end
T.near(h.probes.b.szz[1], s2.szz[bn], 1e-8, "stress probe szz = FE static at its node")
T.near(h.probes.b.vm[#h.t], s2.vm[bn], 1e-8, "stress probe vm = FE static (still at rest)")
T.near(h.probes.bt.szz[1], s3.szz[bn], 1e-8, "total stress probe = FE static under self-weight + load")
T.check(h.probes.b.sxx ~= nil and h.probes.b.szx ~= nil, "a vm probe records the six stresses")
-- total fields: self-weight + load
local fg = h:field{ index = 1, gravity = true, part = "ballast" }
local ug, ref3 = fg:displacements(), {}
for i = 1, nn do for d = 1, 3 do ref3[3 * (i - 1) + d] = select(d, r3:u(i)) end end
T.check(maxdiff(ug, ref3, 3 * nn) < 1e-8, "gravity = true: u = FE static under self-weight + load")
T.check(maxdiff(fg:field("szz"), s3.szz, nn) < 1e-8, "gravity = true: total szz = FE static")
local fgs = h:fields{ fields = "szz", gravity = true, part = "ballast", every = 2 }
T.check(maxdiff(fgs.szz[1], s3.szz, nn) < 1e-8, "h:fields gravity = true: total S q + sigma_g")

-- CSV header units
local csv = T.tmp("results.csv")
h:write_csv(csv)
local fh = io.open(csv)
local head = fh:read("l")
fh:close()
T.check(head:find("probes.b.szz [Pa]", 1, true) and head:find("probes.b.vm [Pa]", 1, true)
        and head:find("probes.mid.uz [m]", 1, true) and head:find("t [s]", 1, true),
        "CSV header carries the units of the stress probes: " .. head:sub(1, 80))

-- a running load: u = Phi q against the modal sum in Lua, and against the node probe
local v = 20
local run = ballast.simulation{ model = m, modes = modes, layout = lay,
  loads = { { path = "right", force = { 0, 0, -P }, speed = v } },
  probes = { mid = { node = mid } }, t_end = 0.9 * lay.length / v, dt = 2e-4, every = 1e-3,
  progress = false }
local hr = run:run()
local q = run:state().q
local fl = hr:field{ index = #hr.t }
T.eq(fl.index, #hr.t, "field of the last row")
local worst, scale = 0, 0
for i = 1, nn, 7 do
  local s = { 0, 0, 0 }
  for j = 1, #q do
    local a, b, c = modes:shape(j, i)
    s[1], s[2], s[3] = s[1] + a * q[j], s[2] + b * q[j], s[3] + c * q[j]
  end
  local ux, uy, uz = fl:u(i)
  worst = math.max(worst, math.abs(ux - s[1]), math.abs(uy - s[2]), math.abs(uz - s[3]))
  scale = math.max(scale, math.abs(s[3]))
end
print(string.format("u = Phi q vs the modal sum of modes:shape: %.2e (of %.3g m)", worst / scale, scale))
T.check(worst <= 1e-12 * scale, "recovery equals Phi q computed directly (1e-12)")
local fr = hr:fields{ fields = { "uz" }, nodes = { mid, rn[2] } }
local dmax = 0
for k = 1, #fr.t do dmax = math.max(dmax, math.abs(fr.uz[k][1] - hr.probes.mid.uz[fr.index[k]])) end
T.check(dmax <= 1e-12 * 1e-3, "h:fields at a node = the run's node probe (1e-12 of a mm)")
T.check(#fr.uz[1] == 2, "h:fields nodes = {...}: one value per node asked")

-- memory: all nodes x all frames refused under a small budget, with the parameter to change
ballast.options{ memory = "200k" }
T.raises(function() hr:fields{ fields = { "ux", "uy", "uz" } } end, "every = %d+.*write_pvd",
         "h:fields beyond the memory budget is refused naming every = and h:write_pvd")
local dir = T.tmp("pvd")
local info = hr:write_pvd(dir, { fields = { "ux", "uy", "uz", "szz" }, part = "ballast" })
T.eq(info.frames, #hr.t, "write_pvd streams every frame under the same budget")
ballast.options{ memory = false }
local pvd = io.open(info.pvd):read("a")
local nds = 0
for _ in pvd:gmatch("<DataSet") do nds = nds + 1 end
T.eq(nds, #hr.t, ".pvd lists one dataset per frame")

-- animation: PNG frames with a fixed side camera; one colour range; the wheel marker
local out = T.tmp("anim.png")
local L = lay.length
local box = { { 0, -lay.halfwidth, lay.bottom }, { L, lay.halfwidth, 0.2 } }
local a = hr:animate{ path = out, field = "uz", every = 10, scale = 200, ffmpeg = false,
                      camera = { preset = "side", box = box }, size = { 640, 360 }, axes = false }
T.eq(#a.frames, #a.t, "one PNG per frame")
local lo, hi = math.huge, -math.huge
local fa = hr:fields{ fields = "uz", every = 10 }
for k = 1, #fa.t do for i = 1, nn do lo = math.min(lo, fa.uz[k][i]); hi = math.max(hi, fa.uz[k][i]) end end
T.near(a.range[1], lo, 1e-12, "colour range = min over all frames")
T.near(a.range[2], hi, 1e-12, "colour range = max over all frames")
local a2 = hr:animate{ out = T.tmp("anim_mm.png"), field = "uz", every = 10, field_scale = 1000, units = "mm",
                       ffmpeg = false, camera = { preset = "side", box = box }, size = { 160, 90 } }
T.near(a2.range[1], 1000 * lo, 1e-12, "the colour range is in displayed units (field_scale)")
-- where the camera puts x: a single render with the same options gives the viewport
local k = #a.frames // 2 + 1
local one = ballast.render{ model = m, out = T.tmp("one.png"), deform = hr:field{ index = fa.index[k] },
                            scale = 200, field = "uz", range = a.range, camera = { preset = "side", box = box },
                            size = { 640, 360 }, wheel = a.wheel_x[k], axes = false }
local vp = one.viewport                       -- x0, y0, x1, y1 (1-based, inclusive)
local vw, vh = vp[3] - vp[1] + 1, vp[4] - vp[2] + 1
-- orthographic fit of the box (renderer/camera.c): hh = max(half z, half x / aspect) * 1.06
local hx, hz = 0.5 * L, 0.5 * (box[2][3] - box[1][3])
local hh = math.max(hz, hx / (vw / vh)) * 1.06
local hw = hh * vw / vh
local px = vp[1] - 1 + 0.5 * vw + (a.wheel_x[k] - 0.5 * L) / hw * 0.5 * vw
local img = ballast.read_png(a.frames[k])
local sx, n = 0, 0
for y = 1, img.height do
  for x = 1, img.width do
    local r, g, b = img:pixel(x, y)
    if r > 190 and g < 80 and b < 80 then sx, n = sx + x, n + 1 end
  end
end
T.check(n > 10, "the wheel marker is drawn (" .. n .. " red pixels)")
local cx = sx / math.max(n, 1)
print(string.format("wheel at x = %.3f m: marker centre column %.1f px, predicted %.1f px", a.wheel_x[k], cx, px))
T.abs(cx, px + 0.5, 2.0, "the wheel marker sits at the pixel predicted from the wheel position")

-- several runs in one plot: the running load and the standing one, by their labels
local pcsv = T.tmp("two_runs.csv")
hr:plot{ y = "probes.mid.uz", runs = { h }, run_labels = { "20 m/s", "at rest" }, csv = pcsv }
local n20, nrest, last20 = 0, 0, nil
for line in io.lines(pcsv) do
  local lab, x, y = line:match("^([^,]+),([^,]+),([^,]+)$")
  if lab == "20 m/s" then n20 = n20 + 1; last20 = tonumber(y) elseif lab == "at rest" then nrest = nrest + 1 end
end
T.eq(n20, #hr.t, "two-run plot: every sample of the first run")
T.eq(nrest, #h.t, "two-run plot: every sample of the second run")
T.near(last20, hr.probes.mid.uz[#hr.t], 1e-9, "two-run plot: the first run's values")
-- errors name the function and the value (a %g in a Lua error format once gave
-- "invalid option '%g' to 'lua_pushfstring'")
T.raises(function() hr:field{ t = 0 / 0 } end, "history:field: field 't' is NaN", "t = NaN")
T.raises(function() hr:fields{ fields = "uz", from = 0.05, to = 0.01 } end, "to = 0%.01 s is before from = 0%.05 s", "to < from")
T.raises(function() hr:animate{ out = T.tmp("x.png"), span = -1 } end, "span = %-1 must be > 0", "negative span")
T.raises(function() hr:animate{ field = "uz" } end, "missing required field 'path'", "animate without path")
T.raises(function() hr:plot{ y = "probes.mid.uz", runs = { {} }, csv = pcsv } end,
         "runs%[1%] is not the history", "runs must be histories")
T.done()
