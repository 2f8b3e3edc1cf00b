-- verification_track.lua: the seed's verification track (dissertation Table I, Fig. 1/6):
-- builds it, checks the static rail deflection under a 100 kN wheel load against a beam on
-- elastic foundation (and plots it along the rail), computes the lowest modes with static
-- corrections at the rail nodes (without them the soil modes capture only a fraction of the
-- rail's static flexibility: Model:modal's truncation check), saves the modes, exports .vtu
-- files for ParaView and renders PNGs.  BALLAST_SMALL=1 runs a coarse, fast version.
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
-- the rail deflection line against the beam-on-elastic-foundation bracket
local rx, rw = {}, {}
for k, i in ipairs(layout.rails.right.nodes) do
  local _, _, uz = r:u(i)
  rx[k], rw[k] = layout.rails.right.x[k], uz * 1e3
end
local xa, xb = layout.sleeper_x[mid], {}
for j = 0, 200 do xb[j + 1] = layout.length * j / 200 end
local function boef_line(ks, label)
  local k = 1 / (1 / 26.5e7 + 2 / ks) / s
  local beta, ys = (k / (4 * EI)) ^ 0.25, {}
  for j, x in ipairs(xb) do
    local bx = beta * math.abs(x - xa)
    ys[j] = -100e3 * beta / (2 * k) * math.exp(-bx) * (math.cos(bx) + math.sin(bx)) * 1e3
  end
  return { x = xb, y = ys, dashed = true, label = label }
end
ballast.plot{ series = { { x = rx, y = rw, label = "FE, right rail", markers = true },
                         boef_line(track.support_stiffness{ width = dx }, "beam on elastic foundation, soft bound"),
                         boef_line(track.support_stiffness{ width = dx, modulus = "oedometric", spacing = 1e3,
                                     nu = { ballast = 0.3, subballast = 0.35, subgrade = 0.35 } },
                                   "beam on elastic foundation, stiff bound") },
              xlabel = "x along the track [m]", ylabel = "rail deflection uz [mm]",
              title = string.format("2 x 100 kN above sleeper %d (x = %.2f m)", mid, xa), legend = "lower right",
              size = small and { 600, 375 } or { 1200, 750 }, out = out .. "/verification_track_rail.png" }
wrote(out .. "/verification_track_rail.png", "rail deflection line vs beam on elastic foundation")

-- modes (the seed used 300) and static corrections for unit vertical loads at the rail
-- nodes, so the basis reproduces the rail's static deflection under a wheel exactly
-- (without them 300 modes capture well under the 95 % the truncation check asks for)
local m2 = track.ballasted{ resolution = res }
local modes = m2:modal{ count = nmodes, enrich = { nodes = m2:select{ set = "rail" } } }
print(modes)
print(string.format("static flexibility captured at the rail nodes: %.1f %% (worst node), %.1f %% (mean)",
                    100 * modes.truncation.rail.captured, 100 * modes.truncation.rail.mean))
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
