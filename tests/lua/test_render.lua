-- test_render.lua: ballast.render / render_sequence / plot / read_png from Lua, headless.
-- Checks: a cantilever (ballast.model + solve_static) rendered deformed by its StaticResult
-- (uz range equals the result's own max |uz|: the colour range is the field's), framing
-- (the solid is where the side camera puts it), bad input (unknown field, wrong length,
-- zero size, unwritable path, typo keys: clear errors and no file left), frame sequences
-- with a fixed colour range (the union of the frames' ranges), plots (values at the right
-- pixels, CSV round trip).
local ballast = require "ballast"
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")

local function exists(p) local f = io.open(p, "rb"); if f then f:close() end; return f ~= nil end

local m = ballast.model()
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:block{ box = {{0, 0, 0}, {10, 1, 1}}, n = {20, 2, 2}, material = "steel" }
m:fix{ nodes = m:select{ box = {{-0.01, -1, -1}, {0.01, 2, 2}} }, dof = {"ux", "uy", "uz"} }
m:load{ nodes = m:select{ box = {{9.99, -1, -1}, {10.01, 2, 2}} }, force = {0, 0, -1e5} }
local r = m:solve_static()
local uzmax = r:max("uz")

-- deformed render coloured by uz: the colour range is the field's min..max
local out = T.tmp("render_cantilever.png")
os.remove(out)
local info = ballast.render{ model = m, deform = r, scale = 20, field = "uz", camera = "side",
                             size = {400, 240}, out = out, title = "cantilever", time = 0.1,
                             speed = 30, wheel = 5 }
T.check(exists(out), "PNG written")
T.near(info.range[1], uzmax, 1e-12, "colour range min = most negative uz")
T.abs(info.range[2], 0, 1e-12, "colour range max = 0 at the clamp")
T.eq(info.faces, 2 * (20 * 2 + 2 * 2 + 2 * 20), "exterior faces of a 20x2x2 block")
local img = ballast.read_png(out)
T.eq(img.width, 400, "width"); T.eq(img.height, 240, "height")
T.eq(tostring(img), "Image: 400 x 240 pixels", "Image tostring")
T.raises(function() img:pixel(401, 1) end, "outside 1..400 x 1..240", "pixel out of range")
T.raises(function() ballast.read_png(T.tmp("no_such.png")) end, "cannot read PNG", "missing PNG")
-- the tip (x = 10) is purple (viridis low end: deflected most), the clamp end yellow-green
-- side view: x from the left; find the leftmost and rightmost non-white pixels on the mid row
local row
local top, bot
-- (rows of the 3D viewport only: the band under it holds the axes, scale bar and caption)
local vp = info.viewport
for y = vp[2], vp[4] do
  local cr, cg, cb = img:pixel(100, y)
  if cr + cg + cb < 700 then top = top or y; bot = y end
end
T.check(top and bot - top > 10, "solid found on the middle column")
row = math.floor((top + bot) / 2)
local xl, xr
for x = 1, 300 do
  local cr, cg, cb = img:pixel(x, row)
  if cr + cg + cb < 700 then xl = xl or x; xr = x end
end
T.check(xl and xr and xr - xl > 200, "solid spans the viewport")
local r1, g1 = img:pixel(xl + 3, row)
local r2, g2, b2 = img:pixel(xr - 3, row)
T.check(g1 > g2 + 60 and b2 > g2 - 40, string.format("clamp end green-yellow (%d,%d) vs tip purple (%d,%d,%d)", r1, g1, r2, g2, b2))

-- a stress field (von Mises from Model:stresses, one value per node): the colour range is
-- its min..max, and field_scale / units relabel it in MPa
local st = m:stresses(r)
local vmin, vmax = math.huge, -math.huge
for _, v in ipairs(st.vm) do vmin = math.min(vmin, v); vmax = math.max(vmax, v) end
local sinfo = ballast.render{ model = m, deform = r, scale = 20, field = st.vm, label = "von Mises",
  field_scale = 1e-6, units = "MPa", colormap = "inferno", size = {300, 160},
  out = T.tmp("render_vm.png") }
T.near(sinfo.range[1], vmin * 1e-6, 1e-12, "von Mises range min")
T.near(sinfo.range[2], vmax * 1e-6, 1e-12, "von Mises range max")

-- diverging map with a symmetric range: {-a, a} with a = max |uz|
local sym = ballast.render{ model = m, deform = r, field = "uz", colormap = "coolwarm",
  symmetric = true, size = {200, 120}, out = T.tmp("render_sym.png") }
T.near(sym.range[1], -math.abs(uzmax), 1e-12, "symmetric min")
T.near(sym.range[2], math.abs(uzmax), 1e-12, "symmetric max")
T.raises(function() ballast.render{ model = m, colormap = "rainbow", out = T.tmp("cm.png") } end,
         "unknown colormap 'rainbow'", "unknown colour map")

-- bad input: clear errors, nothing left behind
local bad = T.tmp("render_bad.png")
os.remove(bad)
T.raises(function() ballast.render{ model = m, field = "vonmisses", out = bad } end,
         "unknown field 'vonmisses'", "unknown field")
T.raises(function() ballast.render{ model = m, field = {1, 2, 3}, out = bad } end,
         "the field has 3 values; the model has 189 nodes and 80 elements", "wrong length")
T.raises(function() ballast.render{ model = m, size = {0, 100}, out = bad } end,
         "size {0, 100}", "zero size")
T.raises(function() ballast.render{ model = m, out = "/nonexistent-dir/x.png" } end,
         "cannot write '/nonexistent%-dir/x.png'", "unwritable path")
T.raises(function() ballast.render{ model = m, feild = "uz", out = bad } end,
         "did you mean 'field'", "typo key")
T.raises(function() ballast.render{ model = m, field = "uz", out = bad } end,
         "needs deform", "displacement field without deform")
T.raises(function() ballast.render{ model = m, deform = {1, 2}, out = bad } end,
         "deform has 2 values", "deform length")
T.raises(function() ballast.render{ model = m, camera = "isometric", out = bad } end,
         "camera", "unknown camera")
-- a result object with a strict __index (raises on unknown keys) and :displacements()
local strict = setmetatable({}, { __index = function(_, k)
  if k == "displacements" then
    return function() local d = {}; for i = 1, 3 * 189 do d[i] = 0 end; return d end
  end
  error("no field " .. k)
end })
T.check(ballast.render{ model = m, deform = strict, size = {64, 64}, out = T.tmp("strict.png") }.out,
        "object with a strict __index and :displacements()")
T.raises(function() ballast.render{ model = ballast.model(), out = bad } end,
         "nothing to draw", "empty model")
T.check(not exists(bad), "no partial file after errors")

-- element field (part id) and a zoom box; free perspective camera
T.check(ballast.render{ model = m, field = "part", camera = { box = {{0, 0, 0}, {2, 1, 1}} },
                        size = {200, 120}, out = T.tmp("render_part.png") }.range ~= nil, "cell field")
ballast.render{ model = m, deform = r, scale = 10, field = "umag", size = {200, 120}, ghost = true,
                camera = { eye = {-5, -8, 6}, target = {5, 0.5, 0.5}, perspective = true },
                out = T.tmp("render_free.png"), edges = false, colormap = "plasma" }
T.check(exists(T.tmp("render_free.png")), "free camera")

-- frame sequence: fixed colour range = union of the frames' ranges; PNG frames without ffmpeg
local seq = ballast.render_sequence{ model = m, field = "uz", size = {160, 100}, ffmpeg = false,
  frames = { {deform = r, scale = 0.5}, {deform = r, scale = 1}, {deform = r, scale = 2} },
  out = T.tmp("seq_uz.mp4") }
T.eq(#seq.frames, 3, "three PNG frames")
for _, p in ipairs(seq.frames) do T.check(exists(p), "frame " .. p) end
T.near(seq.range[1], uzmax, 1e-12, "sequence range spans all frames")
local seq2 = ballast.render_sequence{ model = m, count = 2, size = {160, 100},
  frames = function(i) return { deform = r, scale = i, field = "uz", time = i * 0.01 } end,
  out = T.tmp("seqf.png") }
T.eq(#seq2.frames, 2, "frames from a function")
T.raises(function() ballast.render_sequence{ model = m, frames = {}, out = T.tmp("e.png") } end,
         "no frames", "empty sequence")

-- animation through an encoder: a stand-in "ffmpeg" (a shell script that copies the first
-- frame to its output) checks the plumbing: frames in a temporary directory, the encoder's
-- output renamed into place, the frames removed; a failing encoder leaves nothing
local fake = T.tmp("fake_ffmpeg.sh")
local fh = io.open(fake, "w")
fh:write('#!/bin/sh\nwhile [ $# -gt 1 ]; do [ "$1" = "-i" ] && pat=$2; shift; done\n',
         'cp "$(printf "$pat" 1)" "$1"\n')
fh:close()
os.execute("chmod +x " .. fake)
local bad_enc = T.tmp("failing_ffmpeg.sh")
fh = io.open(bad_enc, "w"); fh:write("#!/bin/sh\nexit 1\n"); fh:close()
os.execute("chmod +x " .. bad_enc)
local anim = T.tmp("anim_uz.mp4")
os.remove(anim)
local an = ballast.render_sequence{ model = m, field = "uz", size = {160, 100}, ffmpeg = fake,
  frames = { {deform = r, scale = 1}, {deform = r, scale = 2} }, out = anim }
T.eq(an.animation, anim, "animation path returned")
local ai = ballast.read_png(anim)  -- the stand-in copied frame 1 (a PNG)
T.eq(ai.width, 160, "encoder got the frames")
local function leftovers()
  local p = io.popen("ls " .. T.tmp("") .. " | grep -c -e 'anim_uz.*frames-' -e 'anim_uz.*tmp-'")
  local n = tonumber(p:read("l")); p:close(); return n
end
T.eq(leftovers(), 0, "frame directory and temporaries removed")
local anim2 = T.tmp("anim_fail.mp4")
T.raises(function() ballast.render_sequence{ model = m, size = {160, 100}, ffmpeg = bad_enc,
  frames = { {deform = r} }, out = anim2 } end, "ffmpeg failed", "failing encoder")
T.check(not exists(anim2), "no animation after a failed encode")
T.raises(function() ballast.render_sequence{ model = m, size = {160, 100}, ffmpeg = fake,
  range = {-1, 1}, count = 3, out = T.tmp("anim_uz.mp4"),
  frames = function(i) if i == 2 then error("frame 2 is broken") end; return { deform = r } end }
  end, "frame 2 is broken", "error in a frame propagates")
T.eq(leftovers(), 0, "no frame directory left after an error in a frame")
T.raises(function() ballast.render_sequence{ model = m, ffmpeg = "/nonexistent/ffmpeg",
  frames = { {deform = r} }, out = anim2 } end, "not an executable", "missing encoder")

-- mode shapes: deform = modes, mode = j, amplitude = modal coordinate; the colour bar
-- shows uz / max |u| of the mode, so the fixed range of an 8-frame cycle is
-- +- max |phi_z| / max |phi| (both from modes:shape)
local modes = m:modal{ count = 2 }
local phimax, umax = 0, 0
for n = 1, 189 do
  local ux, uy, uz = modes:shape(1, n)
  phimax = math.max(phimax, math.abs(uz))
  umax = math.max(umax, math.sqrt(ux * ux + uy * uy + uz * uz))
end
local frames = {}
for k = 0, 7 do frames[#frames + 1] = { amplitude = math.cos(2 * math.pi * k / 8), time = k } end
local ms = ballast.render_sequence{ model = m, deform = modes, mode = 1, scale = 200,
  field = "uz", size = {160, 100}, frames = frames, out = T.tmp("mode1.png") }
T.eq(#ms.frames, 8, "eight mode frames")
T.near(ms.range[2], phimax / umax, 1e-9, "mode range max = max |phi_z| / max |phi|")
T.near(ms.range[1], -phimax / umax, 1e-9, "mode range min = -max |phi_z| / max |phi|")
T.raises(function() ballast.render{ model = m, deform = modes, out = bad } end,
         "give mode = j", "modes without mode")

-- plots: y = x at known pixels, legend, CSV round trip
local xs, ys, y2 = {}, {}, {}
for i = 0, 100 do xs[#xs + 1] = i / 10; ys[#ys + 1] = i / 10; y2[#y2 + 1] = 10 - i / 10 end
local p = ballast.plot{ series = { {x = xs, y = ys, label = "rising", color = "#d62728"},
                                   {x = xs, y = y2, label = "falling", dashed = true} },
                        xlabel = "time [s]", ylabel = "force [kN]", xrange = {0, 10},
                        yrange = {0, 10}, out = T.tmp("plot_lua.png"), csv = T.tmp("plot_lua.csv"),
                        size = {600, 400}, insets = { {x = {4, 6}, pos = {0.05, 0.05, 0.3, 0.3}} } }
local a = p.axes
T.eq(a.x0, 0, "xrange kept"); T.eq(a.y1, 10, "yrange kept")
local pim = ballast.read_png(p.out)
local function px(x, y) return math.floor(a.left + x / 10 * (a.right - a.left)) + 1,
                               math.floor(a.bottom - y / 10 * (a.bottom - a.top)) + 1 end
local hx, hy = px(8, 8)
local cr, cg, cb = pim:pixel(hx, hy)
T.check(cr > 180 and cg < 90 and cb < 90, string.format("red series at (8, 8): %d %d %d", cr, cg, cb))
local wx, wy = px(8, 3)
cr, cg, cb = pim:pixel(wx, wy)
T.check(cr > 200 and cg > 200 and cb > 200, "background off the series")
local f = io.open(p.csv); local header = f:read("l"); local first = f:read("l"); f:close()
T.eq(header, "time [s],rising [kN],falling [kN]", "CSV header keeps the y unit")
T.eq(first, "0,0,10", "CSV first row")
T.raises(function() ballast.plot{ series = { {x = {1, 2}, y = {1}} }, out = T.tmp("p.png") } end,
         "x has 2 values and y has 1", "series length mismatch")
T.raises(function() ballast.plot{ series = {}, out = T.tmp("p.png") } end, "series is empty", "no series")

-- the dashed plot of issue 13 that never returned (a dash remainder below the spacing of
-- doubles stalled the dash loop), and every series/plot option on degenerate data: each
-- call must finish, and quickly (the C test test_render_plot runs the full matrix with a
-- watchdog)
local t0 = os.clock()
local d = ballast.plot{ series = { { x = {0, 1, 2, 3}, y = {0, 10, -10, 0}, dashed = true } },
                        out = T.tmp("plot_dashed_issue13.png") }
T.check(exists(d.out), "dashed zig-zag plot written")
local degenerate = {
  constant = { x = {0, 1, 2, 3}, y = {5, 5, 5, 5} },
  single = { x = {2}, y = {3} },
  zero = { x = {0, 0, 0}, y = {0, 0, 0} },
  huge = { x = {-1e300, 0, 1e300}, y = {1e300, -1e300, 1e300} },
  tiny = { x = {0, 1e-300, 2e-300}, y = {0, -1e-300, 1e-300} },
  offset = { x = {1e17, 1e17 + 16, 1e17 + 32}, y = {1, 2, 1} },
}
for name, data in pairs(degenerate) do
  for _, opt in ipairs{ {}, { dashed = true }, { markers = true }, { dashed = true, markers = true, width = 8 } } do
    local ser = { x = data.x, y = data.y, label = name }
    for k, v in pairs(opt) do ser[k] = v end
    local ok, err = pcall(ballast.plot, { series = { ser }, legend = "lower left", grid = false,
      insets = { { x = { data.x[1], data.x[#data.x] + 1 } } }, out = T.tmp("plot_degenerate.png") })
    T.check(ok or tostring(err):match("inset"), name .. " plot finishes: " .. tostring(err))
  end
end
T.check(os.clock() - t0 < 20, string.format("degenerate plots took %.1f s CPU", os.clock() - t0))
T.raises(function() ballast.plot{ series = { { x = {}, y = {} } }, out = T.tmp("plot_empty.png") } end,
         "need equal, >= 1", "an empty series is an error, not a hang")
T.raises(function() ballast.plot{ series = { { x = {0 / 0}, y = {1} } }, out = T.tmp("plot_nan.png") } end,
         "no finite point", "a series without a finite point is an error")
-- atomic output never replaces a special file (core/atomic.h): a FIFO named like the target
-- stays a FIFO, and the error says why (a directory likewise)
do
  local fifo = T.tmp("atomic_fifo.png")
  os.remove(fifo)
  assert(os.execute("mkfifo '" .. fifo .. "'"))
  T.raises(function() ballast.plot{ series = { { x = {0, 1}, y = {0, 1} } }, out = fifo } end,
           "is not a regular file", "plot onto a FIFO")
  local p = io.popen("stat -c %F '" .. fifo .. "'"); local kind = p:read("l"); p:close()
  T.eq(kind, "fifo", "the FIFO is still a FIFO")
  os.remove(fifo)
end

T.done()
