-- test_render_demo.lua: the README demo's pictures explain themselves (issue 13), checked
-- at the screenshot level on the verification track at the small example resolution, with
-- the render calls of examples/verification_track.lua:
--   static render: the caption names the magnification ("deformation x300") and its text is
--   in the caption rectangle; the colour bar reads "uz [mm]" and shows the viridis ends;
--   the default camera frames the flexible track (the box from the layout's documented
--   fields length, halfwidth, bottom, rail_z), which then fills a sensible share of the
--   viewport -- against framing everything, where the 2 x 20 m rigid rail ends make it a
--   strip; part outlines add lines;
--   mode render: the automatic magnification draws the largest displacement at 8 % of the
--   model size (max |phi| from modes:shape, size from the layout), i.e. many pixels on the
--   scale-bar's own pixels per metre; the colour bar reads "uz / max|u| [-]" and its range
--   is min..max phi_z / max |phi|;
--   units on every colour bar: "|u| [m]", a field_scale turned into a prefix ("mm"), "[?]"
--   for an array without units.
local ballast = require "ballast"
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")

local model, layout = ballast.track.ballasted{ resolution = 0.3 }   -- no require needed
local mid = (#layout.sleeper_x + 1) // 2
local a = ballast.track.probe.rail_above_sleeper(model, mid, "right")
local b = ballast.track.probe.rail_above_sleeper(model, mid, "left")
model:load{ nodes = { a, b }, force = { 0, 0, -100e3 } }
local r = model:solve_static()
local size = { 640, 360 }

local function dark_count(img, box)
  local n = 0
  for y = box[2], box[4] do
    for x = box[1], box[3] do
      local cr, cg, cb = img:pixel(x, y)
      if cr + cg + cb < 300 then n = n + 1 end
    end
  end
  return n
end

local function has_colour(img, box, want, tol)
  for y = box[2], box[4] do
    for x = box[1], box[3] do
      local cr, cg, cb = img:pixel(x, y)
      if math.abs(cr - want[1]) <= tol and math.abs(cg - want[2]) <= tol and
         math.abs(cb - want[3]) <= tol then return true end
    end
  end
  return false
end

-- share of the viewport covered by the model (non-white pixels)
local function coverage(img, vp)
  local n, tot = 0, 0
  for y = vp[2], vp[4], 2 do
    for x = vp[1], vp[3], 2 do
      local cr, cg, cb = img:pixel(x, y)
      tot = tot + 1
      if cr + cg + cb < 735 then n = n + 1 end
    end
  end
  return n / tot
end

-- the demo's static render (examples/verification_track.lua)
local out = T.tmp("demo_static.png")
local info = ballast.render{ model = model, deform = r, scale = 300, field = "uz", field_scale = 1000,
                             units = "mm", outlines = true, size = size, out = out,
                             title = "verification track: 2 x 100 kN above sleeper " .. mid }
local img = ballast.read_png(out)
T.eq(info.caption, "deformation \u{d7}300", "caption names the magnification")
T.check(dark_count(img, info.caption_box) > 60, "caption text drawn in its box")
T.eq(info.colorbar.caption, "uz [mm]", "colour bar caption with its unit")
T.check(has_colour(img, info.colorbar.box, { 0xfd, 0xe7, 0x25 }, 6), "viridis top end in the bar")
T.check(has_colour(img, info.colorbar.box, { 0x44, 0x01, 0x54 }, 6), "viridis bottom end in the bar")
T.check(info.axes_box ~= nil and info.scale_bar > 0, "axes triad and scale bar drawn")
-- framing: the flexible track, from the layout's fields
local f = info.frame
T.abs(f[1][1], 0, 1e-9, "frame starts at the first flexible rail node (x = 0)")
T.abs(f[2][1], layout.length, 1e-9, "frame ends at layout.length")
T.abs(f[1][2], -layout.halfwidth, 1e-9, "frame y from -layout.halfwidth")
T.abs(f[2][2], layout.halfwidth, 1e-9, "frame y to layout.halfwidth")
T.check(f[1][3] <= layout.bottom + 1e-9 and f[1][3] > layout.bottom - 0.01, "frame z from layout.bottom")
T.check(f[2][3] >= layout.rail_z - 1e-3 and f[2][3] < layout.rail_z + 0.05, "frame z to the rail")
local share = coverage(img, info.viewport)
local all = ballast.render{ model = model, deform = r, scale = 300, field = "uz", field_scale = 1000,
                            units = "mm", size = size, camera = { frame = "all" }, out = T.tmp("demo_all.png") }
local share_all = coverage(ballast.read_png(all.out), all.viewport)
T.check(share > 0.25, string.format("the flexible track fills %.0f %% of the viewport", 100 * share))
T.check(share_all < share / 2, string.format("framing everything (rigid rail ends) leaves %.0f %% (flexible: %.0f %%)", 100 * share_all, 100 * share))
T.abs(all.frame[1][1], -20, 1e-9, "frame = 'all' includes the 20 m rigid rail end")
-- part outlines add bold lines
local plain = ballast.render{ model = model, deform = r, scale = 300, field = "uz", field_scale = 1000,
                              units = "mm", size = size, edges = false, out = T.tmp("demo_plain.png") }
local outl = ballast.render{ model = model, deform = r, scale = 300, field = "uz", field_scale = 1000,
                             units = "mm", size = size, edges = false, outlines = true, out = T.tmp("demo_outl.png") }
T.check(dark_count(ballast.read_png(outl.out), outl.viewport) >
        dark_count(ballast.read_png(plain.out), plain.viewport) + 200, "outlines drawn")

-- the demo's mode render: automatic magnification
local modes = model:modal{ count = 2, check = false }
local mi = ballast.render{ model = model, deform = modes, mode = 1, field = "uz", size = size,
                           title = string.format("mode 1: %.2f Hz", modes.frequencies[1]),
                           out = T.tmp("demo_mode1.png") }
local umax, zmin, zmax = 0, math.huge, -math.huge
for n = 1, model.nnodes do
  local ux, uy, uz = modes:shape(1, n)
  umax = math.max(umax, math.sqrt(ux * ux + uy * uy + uz * uz))
  zmin, zmax = math.min(zmin, uz), math.max(zmax, uz)
end
local model_size = math.max(layout.length, 2 * layout.halfwidth, layout.rail_z - layout.bottom)
T.near(mi.scale * umax, 0.08 * model_size, 1e-6, "auto scale: max |u| drawn at 8 % of the model size")
T.check(mi.caption:match("auto: max |u| = 8 %% of the model size"), "caption explains the auto scale: " .. mi.caption)
local ppm = (mi.scale_bar_box[3] - mi.scale_bar_box[1]) / mi.scale_bar
T.check(mi.scale * umax * ppm > 15, string.format("mode deformation visible: %.0f px", mi.scale * umax * ppm))
T.eq(mi.colorbar.caption, "uz / max|u| [-]", "mode colour bar: normalised, unit given")
T.near(mi.range[1], zmin / umax, 1e-9, "mode range min = min phi_z / max |phi|")
T.near(mi.range[2], zmax / umax, 1e-9, "mode range max = max phi_z / max |phi|")
local fixed = ballast.render{ model = model, deform = modes, mode = 1, field = "uz", scale = 100,
                              size = { 200, 120 }, out = T.tmp("demo_mode1_fixed.png") }
T.eq(fixed.scale, 100, "a given scale is kept")
T.check(not fixed.caption:match("auto"), "no auto note with a given scale")

-- units on every colour bar
local u1 = ballast.render{ model = model, deform = r, field = "umag", size = { 200, 120 }, out = T.tmp("u1.png") }
T.eq(u1.colorbar.caption, "|u| [m]", "umag caption")
local u2 = ballast.render{ model = model, deform = r, field = "uz", field_scale = 1000, size = { 200, 120 },
                          out = T.tmp("u2.png") }
T.eq(u2.colorbar.caption, "uz [mm]", "field_scale 1000 on metres -> mm")
local vals = {}
for n = 1, model.nnodes do vals[n] = n end
local u3 = ballast.render{ model = model, field = vals, label = "node", size = { 200, 120 }, out = T.tmp("u3.png") }
T.eq(u3.colorbar.caption, "node [?]", "an array without units says so")
local u4 = ballast.render{ model = model, deform = r, field = "uz", caption = false, axes = false,
                           scale_bar = false, size = { 200, 120 }, out = T.tmp("u4.png") }
T.eq(u4.caption, "", "caption = false")
T.check(u4.axes_box == nil and u4.scale_bar == nil, "axes and scale bar off")
T.raises(function() ballast.render{ model = model, deform = r, scale = "big", out = T.tmp("x.png") } end,
         "scale must be a number or \"auto\"", "bad scale")
T.done()
