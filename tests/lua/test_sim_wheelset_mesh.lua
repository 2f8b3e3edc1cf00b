-- test_sim_wheelset_mesh.lua: the wheelset's contact force on a damped modal track converges
-- with the rail mesh.  A Table II wheelset (+100 kN axle load) at 30 m/s over a 7-sleeper
-- track, 30 modes + rail static corrections, modal damping from the materials and the pads'
-- dashpots (damping = "rayleigh"), with 3 and 6 rail elements per sleeper bay.  Measured
-- (lead, session 2026-12-17): N 51.5..62.9 kN and 52.4..64.4 kN; the undamped track gave
-- 36.7..77.0 and 22.4..79.9 kN (the rail keeps ringing between sleepers), so the mesh
-- sensitivity reported in issue 13/14 came from the missing damping, not from the contact.
-- Checks: the two meshes' extreme forces agree within 4 % of the static wheel load, and
-- stay within 20 % of it (sleeper-passing excitation at 30 m/s).
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

local W2 = (1568 * 9.81 + 100e3) / 2
local function run(rpb)
  local model, layout = track.ballasted{ resolution = 0.5, sleepers = 7, mesh = { rail_per_bay = rpb } }
  local rails = {}
  for _, side in ipairs{ "right", "left" } do
    for _, n in ipairs(layout.rails[side].nodes) do rails[#rails + 1] = n end
  end
  local modes = model:modal{ count = 30, enrich = { nodes = rails, dofs = { "uz" } },
                             damping = "rayleigh", check = false }
  local sim = ballast.simulation{ model = model, modes = modes, layout = layout, progress = false,
    wheelsets = { { x0 = 0.5, speed = 30, axle_load = 100e3 } }, distance = layout.length - 1.5 }
  local h = sim:run()
  local c = h.wheelsets[1].contact.right
  local lo, hi = math.huge, -math.huge
  for i = 1, #h.t do lo = math.min(lo, c.N[i]); hi = math.max(hi, c.N[i]) end
  print(string.format("rail_per_bay %d: N %.1f .. %.1f kN (static %.1f kN)", rpb, lo / 1e3, hi / 1e3, W2 / 1e3))
  return lo, hi
end
local lo3, hi3 = run(3)
local lo6, hi6 = run(6)
T.check(math.abs(hi6 - hi3) < 0.04 * W2, "peak N converges with the rail mesh")
T.check(math.abs(lo6 - lo3) < 0.04 * W2, "lowest N converges with the rail mesh")
for _, v in ipairs{ lo3, hi3, lo6, hi6 } do
  T.check(math.abs(v / W2 - 1) < 0.2, "N within 20 % of the static wheel load: " .. v)
end
T.done()
