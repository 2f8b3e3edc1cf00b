-- test_contact_ecfa.lua: ballast.contact.rail / wheel_rail (3D contact element) from Lua.
-- Reference: a conical wheel (slope 1/40, r0 = 0.46 m) on a straight cylindrical rail
-- head (R = 0.3 m): penetration delta = R - (g (Y0 - Yw) + R + Zc - r0)/sqrt(1 + g^2),
-- N = K_H delta^1.5; creepage xi = 1 - omega rho / V for a wheel rolling at V with
-- angular velocity omega (rho = distance of the wheel contact point below the axle).
-- Rail sides (docs/api/track.md): the left rail at y > 0, the right rail at y < 0; the
-- right-side contact is the mirror image of the left one (same delta, N, angle).
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local c = ballast.contact
local dir = os.getenv("BALLAST_SOURCE") .. "/data/profiles/"

local g, R, r0, Y0 = 1 / 40, 0.3, 0.46, 0.75
local rprof = c.profile(dir .. "circ_r300.prr", { smooth = 1e-10 })
local cone = c.profile{ points = { { -0.06, -0.06 * g }, { 0, 0 }, { 0.06, 0.06 * g } },
                        kind = "wheel", name = "cone" }
local xs = {}
for i = 0, 40 do xs[#xs + 1] = 0.25 * i end
local rail = c.rail{ profile = rprof, x = xs, side = "left", Y0 = Y0, Z0 = 0 }
T.eq(rail.n, 41, "rail nodes")
T.eq(rail.side, "left", "rail side")

local Yw, d0 = 0.751, 1e-4
local Zc = r0 - R + (R - d0) * math.sqrt(1 + g * g) - g * (Y0 - Yw)
local V = 20
local res = c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc },
                          velocity = { V, 0, 0 }, omega = { 0, V / r0, 0 }, mu = 0.3 }
T.eq(res.status, "contact", "in contact")
T.eq(res.ncontact, 1, "one contact")
local ct = res.contacts[1]
T.abs(ct.delta, d0, 1e-9, "penetration (closed form)")
T.near(ct.angle, math.atan(g), 1e-6, "contact angle")
local h = c.hertz{ delta = ct.delta, A = ct.A, B = ct.B, E = 2.1e11, nu = 0.28 }
T.near(ct.N, h.N, 1e-9, "N = K_H delta^1.5")
T.near(ct.a, h.a, 1e-9, "Hertz a")
T.eq(ct.conformal, false, "cone on R = 0.3 m rail head is not conformal")
local rho = Zc - ct.wheel_point[3]
T.abs(ct.xi, 1 - (V / r0) * rho / V, 1e-9, "longitudinal creepage from the velocities")
T.check(ct.Fx * ct.xi < 0, "creep force opposes the creepage")
-- generalized forces: vertical nodal forces sum to -N n_z (reaction on the rail)
local sz = 0
for i = 0, rail.n - 1 do sz = sz + res.Q[6 * i + 3] end
T.near(sz, -ct.force[3], 1e-12, "sum of rail vertical generalized forces")
T.near(res.wheel_force[3], ct.force[3], 1e-12, "wheel force")

-- the right rail (y < 0) is the mirror image
do
  local rr = c.rail{ profile = rprof, x = xs, side = "right", Y0 = -Y0, Z0 = 0 }
  T.eq(rr.side, "right", "right rail")
  local m = c.wheel_rail{ rail = rr, wheel = cone, r0 = r0, position = { 5.1, -Yw, Zc },
                          velocity = { V, 0, 0 }, omega = { 0, V / r0, 0 }, mu = 0.3 }
  local cm = m.contacts[1]
  T.abs(cm.delta, ct.delta, 1e-12, "mirror: penetration")
  T.near(cm.N, ct.N, 1e-9, "mirror: N")
  T.near(cm.angle, ct.angle, 1e-9, "mirror: contact angle (towards the flange)")
  T.near(cm.point[2], -ct.point[2], 1e-9, "mirror: contact point y")
  T.near(cm.force[2], -ct.force[2], 1e-6, "mirror: lateral force")
  T.near(cm.force[3], ct.force[3], 1e-9, "mirror: vertical force")
  T.near(c.rail{ profile = rprof, x = xs }.Y0, -1.5113 / 2, 1e-12, "default: the right rail of ballast.track")
  T.raises(function() c.rail{ profile = rprof, x = xs, side = 1 } end, "must be \"right\"",
           "numeric side refused")
  T.raises(function() c.rail{ profile = rprof, x = xs, side = "right", Y0 = 0.75 } end,
           "wrong side", "right rail at y > 0 refused")
  T.raises(function() c.rail{ profile = rprof, x = xs, side = "middle" } end, "side", "bad side name")
  T.raises(function() c.wheel_rail{ rail = rr, wheel = cone, side = "left", position = { 5.1, -Yw, Zc } } end,
           "is the right rail", "wheel of the other side")
  -- the left wheel placed over the right rail's field side sinks 1 cm into it: an error,
  -- not a 10^8 N force
  T.raises(function() c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc - 0.01 } } end,
           "exceeds max_force", "absurd contact force")
  local big = c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc - 0.01 }, max_force = 1e12 }
  T.check(big.contacts[1].N > 2e6, "max_force raised: " .. big.contacts[1].N)
end

-- the rail deflected 0.05 mm at the contact: penetration drops by ~0.05 mm
local q = {}
for i = 1, 6 * rail.n do q[i] = 0 end
for i = 0, rail.n - 1 do q[6 * i + 3] = -5e-5 end
rail:set_state{ q = q }
res = c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc } }
T.abs(res.contacts[1].delta, d0 - 5e-5 * math.cos(math.atan(g)), 1e-8,
      "penetration follows the rail displacement")

-- the rail's elastic velocity enters the creepages and the penetration rate: rail moving
-- laterally at 0.01 m/s and up at 0.02 m/s under a purely rolling wheel
local qd = {}
for i = 1, 6 * rail.n do qd[i] = 0 end
for i = 0, rail.n - 1 do qd[6 * i + 2] = 0.01; qd[6 * i + 3] = 0.02 end
for i = 0, rail.n - 1 do q[6 * i + 3] = 0 end
rail:set_state{ q = q, qd = qd }
res = c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc },
                    velocity = { V, 0, 0 } }
ct = res.contacts[1]
local n = ct.normal
T.abs(ct.eta, -(0.01 * n[3] - 0.02 * n[2]) / V, 1e-9, "lateral creepage from the rail velocity")
T.abs(ct.delta_dot, 0.01 * n[2] + 0.02 * n[3], 1e-12, "penetration rate from the rail velocity")
rail:set_state{ q = q }

-- lifted wheel: no contact, not an error
res = c.wheel_rail{ rail = rail, wheel = cone, r0 = r0, position = { 5.1, Yw, Zc + 0.02 } }
T.eq(res.ncontact, 0, "lifted: no contact")
T.check(res.status ~= "contact", "lifted: status")
T.raises(function() c.wheel_rail{ rail = rail, wheel = cone, position = { 50, Yw, Zc } } end,
         "outside the rail")
T.raises(function() rail:set_state{ q = { 1, 2, 3 } } end, "must have 246 entries")
T.raises(function() c.wheel_rail{ rail = rail, wheel = cone, speed = 1 } end,
         "unknown parameter 'speed'")
-- docs/api/contact.md's wheel_rail example: S1002 on UIC60, right rail, a tread contact of
-- about 117 kN in total (the old example's rail at Y0 = +0.7534 put the flange in: 3 MN,
-- now refused by max_force)
do
  local wp = c.profile(dir .. "MBench_S1002_v3.prw")
  local rp = c.profile(dir .. "MBench_UIC60_v3.prr")
  local xd = {}
  for i = 0, 40 do xd[#xd + 1] = 0.1 * i end
  local rd = c.rail{ profile = rp, x = xd, side = "right", Y0 = -0.7605 }
  local r = c.wheel_rail{ rail = rd, wheel = wp, position = { 2.0, -0.75, 0.45975 },
                          velocity = { 30, 0, 0 }, omega = { 0, 30 / 0.46, 0 } }
  local sum = 0
  for _, ct in ipairs(r.contacts) do sum = sum + ct.N end
  T.eq(r.status, "contact", "docs example: contact")
  T.check(sum > 1e5 and sum < 1.3e5, "docs example: ~117 kN in total: " .. sum)
  T.check(math.abs(r.contacts[1].angle) < math.rad(3), "docs example: a tread contact (small angle)")
  local old = c.rail{ profile = rp, x = xd, side = "left", Y0 = 0.7534 }
  T.raises(function() c.wheel_rail{ rail = old, wheel = wp, position = { 2.0, 0.75, 0.46 } } end,
           "N = 3%.0%de%+06 N exceeds max_force", "the old example's flange contact is refused")
end

-- a nearly conformal pair (cylindrical wheel on a 2 km crown) is flagged, not silently
-- clamped: B = 1/(2 R) = 2.5e-4 1/m < 1e-3 1/m
do
  local Rc = 2000
  local cyl = c.profile{ points = { { -0.06, 0 }, { 0, 0 }, { 0.06, 0 } }, kind = "wheel", name = "cyl" }
  local pts = {}
  for i = -8, 8 do local y = i * 0.005; pts[#pts + 1] = { y, -y * y / (2 * Rc) } end
  local crown = c.profile{ points = pts, kind = "rail", name = "crown" }
  local flat_rail = c.rail{ profile = crown, x = xs, side = "left", Y0 = Y0, Z0 = 0 }
  local rc = c.wheel_rail{ rail = flat_rail, wheel = cyl, r0 = r0, position = { 5.1, Y0, r0 - 1e-4 } }
  T.eq(rc.status, "contact", "cylinder on a 2 km crown: contact")
  T.near(rc.contacts[1].B, 1 / (2 * Rc), 1e-3, "lateral relative curvature 1/(2R)")
  T.near(rc.contacts[1].A, 1 / (2 * r0), 1e-9, "rolling relative curvature 1/(2 r0)")
  T.eq(rc.contacts[1].conformal, true, "conformal contact flagged")
end

T.done()
