-- bridge_approach.lua: the seed's bridge-approach model (Ch. 4, Tables III-IV, Appendix A)
-- with no slab, a rectangular and an inclined slab: builds the three models, compares the
-- static rail deflection at the seed's probe points (Fig. 24) under a 2 x 100 kN axle load
-- at mid-slab (table and bridge_rail.png: the three deflection lines along the track with
-- the slab and the abutment marked), renders the inclined model by part and deformed,
-- computes its modes with static corrections at the rail nodes (so the basis reproduces the
-- rail's static deflection under a wheel: Model:modal's truncation check), saves them and
-- exports .vtu files.  The output folder is created.
-- Default resolution gives the seed's size (65 995 nodes, 182 396 DOF; measured: 5.4 min
-- wall, 3.3 GB peak memory, an 832 MB .modes file, whose size is printed at the end);
-- BALLAST_SMALL=1 a coarse one.
--   ballast examples/bridge_approach.lua [outdir]
local bridge = require "ballast.bridge"
local track = require "ballast.track"

local small = os.getenv("BALLAST_SMALL") == "1"
local out = (arg and arg[1]) or "."
os.execute("mkdir -p '" .. out .. "'")
local res, nmodes = small and 0.3 or 1, small and 6 or 300
-- the small version also halves the lengths (seed: 12 m approach, 12 m span, 6 m after, 6 m slab)
local dims = small and { approach = 6, span = 6, after = 3, slab_spec = { length = 3 } } or {}
local size = small and { 640, 360 } or { 1600, 900 }

local names = { "away_from_slab", "slab_start", "mid_slab", "last_sleeper_before_abutment",
                "last_rail_node_before_abutment", "first_rail_node_on_abutment",
                "first_sleeper_on_abutment", "mid_bridge" }
local w, lines, lay = {}, {}, nil
local model
for _, slab in ipairs{ "none", "rectangular", "inclined" } do
  local layout
  model, layout = bridge.approach{ slab = slab, resolution = res, approach = dims.approach, span = dims.span,
                                   after = dims.after, slab_spec = dims.slab_spec }
  lay = layout
  print(slab .. ": " .. tostring(model))
  local a, b = track.probe.mid_slab(model), track.probe.mid_slab(model, "left")
  model:load{ nodes = { a, b }, force = { 0, 0, -100e3 } }
  local r = model:solve_static()
  w[slab] = {}
  for _, n in ipairs(names) do
    local i = track.probe[n](model)
    w[slab][n] = -select(3, r:u(i))
  end
  local x, uz = {}, {}
  for k, i in ipairs(layout.rails.right.nodes) do
    x[k] = layout.rails.right.x[k]
    uz[k] = select(3, r:u(i)) * 1e3
  end
  lines[#lines + 1] = { x = x, y = uz, label = slab == "none" and "no slab" or slab .. " slab" }
  model:export(out .. "/bridge_" .. slab .. "_static.vtu", { result = r })
  if slab == "inclined" then
    ballast.render{ model = model, field = "part", outlines = true, size = size,
                    title = "bridge approach with an inclined slab: parts",
                    out = out .. "/bridge_inclined_parts.png" }
    ballast.render{ model = model, deform = r, scale = "auto", field = "uz", field_scale = 1e3, units = "mm",
                    outlines = true, size = size, title = "inclined slab: 2 x 100 kN at mid-slab",
                    out = out .. "/bridge_inclined_static.png" }
  end
end

-- the three deflection lines, with the slab and the abutment face marked
local ymin = 0
for _, s in ipairs(lines) do for _, v in ipairs(s.y) do ymin = math.min(ymin, v) end end
local function mark(x, label) return { x = { x, x }, y = { ymin, 0 }, label = label, dashed = true, color = "#888888" } end
lines[#lines + 1] = mark(lay.slab_x[1], "slab start, abutment face, bridge end")
lines[#lines + 1] = mark(lay.abutment[2])
lines[#lines + 1] = mark(lay.bridge_x[2])
lines[#lines].label = nil
ballast.plot{ series = lines, xlabel = "x along the track [m]", ylabel = "right rail deflection uz [mm]",
              title = "2 x 100 kN at mid-slab: no slab, rectangular, inclined", legend = "lower right",
              size = size, out = out .. "/bridge_rail.png" }

print("static rail deflection [mm] under 2 x 100 kN at mid-slab (change vs no slab)")
print(string.format("  %-32s %9s %17s %17s", "probe", "none", "rectangular", "inclined"))
for _, n in ipairs(names) do
  local a, b, c = w.none[n], w.rectangular[n], w.inclined[n]
  local function pct(v) return math.abs(a) > 0.02 * w.none.mid_slab and string.format("(%+4.0f%%)", 100 * (v / a - 1)) or "       " end
  print(string.format("  %-32s %9.4f %9.4f %s %9.4f %s", n, a * 1e3, b * 1e3, pct(b), c * 1e3, pct(c)))
end

-- modes of the inclined-slab model (the last one built) with static corrections for unit
-- vertical loads at its rail nodes
collectgarbage()
local modes = model:modal{ count = nmodes, enrich = { nodes = model:select{ set = "rail" } } }
print(modes)
print(string.format("static flexibility captured at the rail nodes: %.1f %%", 100 * modes.truncation.rail.captured))
local mpath = out .. "/bridge_inclined.modes"
modes:save(mpath)
local f = assert(io.open(mpath, "rb"))
local bytes = f:seek("end")
f:close()
print(string.format("wrote %s: %.0f MB (%d columns x %d DOF x 8 bytes: Phi for full-field recovery; "
                    .. "modes:restrict(rail nodes) is what a run needs)", mpath, bytes / 2 ^ 20,
                    modes.count + modes.nenrich, modes.ndof))
model:export(out .. "/bridge_inclined.vtu")
print("wrote " .. out .. "/bridge_rail.png, bridge_inclined_parts.png, bridge_inclined_static.png, *.vtu")
