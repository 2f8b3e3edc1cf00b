-- verification_track.lua: the seed's verification track (dissertation Table I, Fig. 1/6):
-- builds it, checks the static rail deflection under a 100 kN wheel load against a beam on
-- elastic foundation, computes the lowest modes, saves the modes, exports .vtu files for
-- ParaView and renders PNGs.  BALLAST_SMALL=1 runs a coarse, fast version.
--   ballast examples/verification_track.lua [outdir]
local ballast = require "ballast"
local track = require "ballast.track"

local small = os.getenv("BALLAST_SMALL") == "1"
local out = (arg and arg[1]) or "."
os.execute("mkdir -p '" .. out .. "'")
local res, nmodes = small and 0.3 or 1, small and 8 or 300

local model, layout = track.ballasted{ resolution = res }     -- Table I defaults
print(model)
for _, part in ipairs(model.parts) do
  print(string.format("  %-11s %12.1f kg", part, model:mass_of(part)))
end

-- static: 100 kN on both wheels of an axle above the middle sleeper
local mid = (#layout.sleeper_x + 1) // 2
local a = track.probe.rail_above_sleeper(model, mid, "right")
local b = track.probe.rail_above_sleeper(model, mid, "left")
model:load{ nodes = { a, b }, force = { 0, 0, -100e3 } }
local r = model:solve_static()
local _, _, w = r:u(a)
-- beam on elastic foundation with the track modulus from pads in series with the layers
-- (2:1 spread; soft bound: Young's moduli, spread capped at the spacing; stiff bound:
-- oedometric moduli, no cap; docs/theory/track.md)
local EI, s = 210e9 * 2010e-8, layout.spacing
local dx = s / layout.cells.per_bay
local function boef(ks)
  local k = 1 / (1 / 26.5e7 + 2 / ks) / s
  return 100e3 * (k / (4 * EI)) ^ 0.25 / (2 * k)
end
local w_soft = boef(track.support_stiffness{ width = dx })
local w_stiff = boef(track.support_stiffness{ width = dx, modulus = "oedometric", spacing = 1e3,
                                              nu = { ballast = 0.3, subballast = 0.35, subgrade = 0.35 } })
print(string.format("rail deflection above sleeper %d: %.3f mm (beam on elastic foundation: %.3f .. %.3f mm)",
                    mid, -w * 1e3, w_stiff * 1e3, w_soft * 1e3))
local written = {}
local function wrote(path, what) written[#written + 1] = string.format("  %-44s %s", path, what) end
model:export(out .. "/verification_track_static.vtu", { result = r })
wrote(out .. "/verification_track_static.vtu", "static solution (ParaView)")
local size = small and { 480, 270 } or { 1600, 900 }
-- the default camera frames the flexible track and its substructure (not the rigid rail
-- ends, 20 m further); the caption names the magnification, outlines separate the parts
ballast.render{ model = model, deform = r, scale = 300, field = "uz", field_scale = 1000, units = "mm",
                outlines = true, size = size, title = "verification track: 2 x 100 kN above sleeper " .. mid,
                out = out .. "/verification_track_static.png" }
wrote(out .. "/verification_track_static.png", "deformed mesh, uz [mm], x300")

-- modes (the seed used 300)
local m2 = track.ballasted{ resolution = res }
local modes = m2:modal{ count = nmodes }
print(modes)
local f = modes.frequencies
local lowest = {}
for i = 1, math.min(#f, 8) do lowest[i] = string.format("%.2f", f[i]) end
print(string.format("lowest frequencies [Hz]: %s", table.concat(lowest, " ")))
modes:save(out .. "/verification_track.modes")
wrote(out .. "/verification_track.modes", string.format("%d modes (ballast.load_modes)", #f))
-- a mode shape is magnified automatically (its largest displacement at 8 % of the model size)
ballast.render{ model = m2, deform = modes, mode = 1, field = "uz", outlines = true, size = size,
                title = string.format("mode 1: %.2f Hz", f[1]), out = out .. "/verification_track_mode1.png" }
wrote(out .. "/verification_track_mode1.png", "mode 1 shape (uz / max|u|)")
m2:export(out .. "/verification_track.vtu")
wrote(out .. "/verification_track.vtu", "mesh with parts (ParaView)")
print("probes:")
local probes, names = track.probe.list(model), {}
for name in pairs(probes) do names[#names + 1] = name end
table.sort(names)
for _, name in ipairs(names) do
  local p = probes[name]
  print(string.format("  %-28s node %6d at (%.3f, %.3f, %.3f)", name, p.node, p.x, p.y, p.z))
end
print("outputs:")
for _, line in ipairs(written) do print(line) end
