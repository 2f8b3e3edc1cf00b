-- recuero_track.lua: the seed's comparison of Ch. 3: the continuum verification track
-- against Recuero's model (rails and sleepers on discrete spring-dampers, no continuum),
-- supported and with the 6th sleeper unsupported.  Static axle load of 2 x 100 kN above
-- sleeper 6; rail deflection and pad extension (rail lift-off from the sleepers) along the
-- track, printed and plotted (recuero_rail.png: the four deflection lines;
-- recuero_pads.png: pad extension, positive = the rail lifts off the sleeper); modes of the
-- Recuero model (the seed's reference used 18) with static corrections at the rail nodes;
-- .vtu output.  The output folder is created.
--   ballast examples/recuero_track.lua [outdir]
local track = require "ballast.track"

local small = os.getenv("BALLAST_SMALL") == "1"
local out = (arg and arg[1]) or "."
os.execute("mkdir -p '" .. out .. "'")
local res = small and 0.3 or 1

local function axle(model, k)
  model:load{ nodes = { (track.probe.rail_above_sleeper(model, k)), (track.probe.rail_above_sleeper(model, k, "left")) },
              force = { 0, 0, -100e3 } }
  return model:solve_static()
end

local rail_series, pad_series = {}, {}
for _, case in ipairs{ { "supported", {} }, { "unsupported sleeper 6", { 6 } } } do
  local cont, lc = track.ballasted{ resolution = res, unsupported = case[2] }
  local rec, lr = track.recuero{ unsupported = case[2] }
  local rc, rr = axle(cont, 6), axle(rec, 6)
  print(string.format("%s: continuum %s", case[1], tostring(cont)))
  print(string.format("%s: Recuero   %s", case[1], tostring(rec)))
  print("  sleeper   rail uz [mm] continuum / Recuero    pad extension [mm] continuum / Recuero")
  local xs, pads = {}, { {}, {} }
  for k = 1, #lc.sleeper_x do
    local function v(m, r)
      local _, _, ur = r:u(track.probe.rail_above_sleeper(m, k))
      local _, _, us = r:u(track.probe.sleeper_seat(m, k))
      return ur * 1e3, (ur - us) * 1e3
    end
    local a1, a2 = v(cont, rc)
    local b1, b2 = v(rec, rr)
    xs[k], pads[1][k], pads[2][k] = lc.sleeper_x[k], a2, b2
    print(string.format("  %4d      %9.4f / %9.4f            %9.4f / %9.4f", k, a1, b1, a2, b2))
  end
  -- the deflection lines of the right rail
  for _, mm in ipairs{ { cont, rc, lc, "continuum" }, { rec, rr, lr, "Recuero" } } do
    local x, w = {}, {}
    for j, i in ipairs(mm[3].rails.right.nodes) do
      local _, _, uz = mm[2]:u(i)
      x[j], w[j] = mm[3].rails.right.x[j], uz * 1e3
    end
    rail_series[#rail_series + 1] = { x = x, y = w, label = mm[4] .. ", " .. case[1], dashed = case[2][1] ~= nil }
  end
  pad_series[#pad_series + 1] = { x = xs, y = pads[1], label = "continuum, " .. case[1], markers = true,
                                  dashed = case[2][1] ~= nil }
  pad_series[#pad_series + 1] = { x = xs, y = pads[2], label = "Recuero, " .. case[1], markers = true,
                                  dashed = case[2][1] ~= nil }
  local tag = case[2][1] and "_unsupported" or ""
  cont:export(out .. "/recuero_continuum" .. tag .. ".vtu", { result = rc })
  rec:export(out .. "/recuero_springs" .. tag .. ".vtu", { result = rr })
end
local size = small and { 640, 400 } or { 1200, 750 }
ballast.plot{ series = rail_series, xlabel = "x along the track [m]", ylabel = "right rail deflection uz [mm]",
              title = "2 x 100 kN above sleeper 6: continuum vs Recuero's springs", legend = "lower left",
              size = size, out = out .. "/recuero_rail.png" }
ballast.plot{ series = pad_series, xlabel = "sleeper position x [m]",
              ylabel = "rail minus sleeper seat uz [mm]", legend = "lower left",
              title = "pad extension (> 0: the rail lifts off; an unsupported continuum sleeper has no pad)",
              size = size,
              out = out .. "/recuero_pads.png" }

local rec = track.recuero{}
-- Recuero's model used 18 modes (seed Ch. 3); static corrections at the rail nodes make the
-- basis reproduce the rail's static deflection (Model:modal's truncation check)
local modes = rec:modal{ count = 18, enrich = { nodes = rec:select{ set = "rail" } } }
print(modes)
print(string.format("static flexibility captured at the rail nodes: %.1f %%", 100 * modes.truncation.captured))
modes:save(out .. "/recuero_track.modes")
print("wrote " .. out .. "/recuero_rail.png, recuero_pads.png, recuero_*.vtu, recuero_track.modes")
