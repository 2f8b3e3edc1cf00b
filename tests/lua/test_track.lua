-- test_track.lua: track.ballasted / track.recuero geometry, counts, masses, boundary
-- conditions and bad parameters, against hand calculations from the parameters
-- (seed Table I and the Appendix A cross-section).
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local track = require "ballast.track"

-- ---- verification track at resolution 0.5: counts from the cell numbers ----------------
local m, lay = track.ballasted{ resolution = 0.5 }
local c = lay.cells
T.eq(c.per_bay, 2, "per_bay 3 x 0.5 rounds to 2")
local ns, nb = 11, 10
local nx = nb * c.per_bay
local ny_soil = 2 * (c.outer + c.shoulder + c.seat) + c.mid
local ny_ball = 2 * (c.shoulder + c.seat) + c.mid
local nz_soil = c.subballast + c.subgrade
local n_solid = (nx + 1) * (ny_soil + 1) * (nz_soil + 1) + (nx + 1) * (ny_ball + 1) * c.ballast
local n_rail = 2 * (nb * c.rail_per_bay + 1 + 2)          -- flexible nodes + 2 far rigid ends
T.eq(m.nnodes, n_solid + n_rail, "node count (sleeper nodes are ballast-top nodes)")
T.eq(m:count("hex8"), nx * ny_soil * nz_soil + nx * ny_ball * c.ballast, "hex count")
T.eq(m:count("beam"), 2 * (nb * c.rail_per_bay + 2) + ns * (2 * c.seat + c.mid), "beam count")
T.eq(m:count("spring"), ns * 2 * 3, "pads: x/y/z at both rails of every sleeper")
T.eq(#lay.sleeper_x, 11, "11 sleepers")
T.near(lay.sleeper_x[11] - lay.sleeper_x[1], 6.5, 1e-12, "flexible length 6.5 m")

-- part masses = rho * volume from Table I and the cross-section
local L, W = 6.5, 6.65
local trap = (1.46 + 2.16) * 0.6                           -- ballast trapezoid area [m^2]
T.near(m:mass_of("ballast"), 1300 * trap * L, 1e-10, "ballast mass")
T.near(m:mass_of("subballast"), 1850 * 2 * W * 0.25 * L, 1e-10, "subballast mass")
T.near(m:mass_of("subgrade"), 1850 * 2 * W * 8.32 * L, 1e-10, "subgrade mass")
T.near(m:mass_of("rail"), 2 * 7700 * 64.5e-4 * L, 1e-10, "flexible rail mass")
T.near(m:mass_of("rigid_rail"), 4 * 7700 * 64.5e-4 * 20, 1e-10, "rigid rail mass (2 x 2 x 20 m)")
T.near(m:mass_of("sleeper"), 11 * 2750 * 513.8e-4 * 2.36, 1e-10, "sleeper mass")

-- every sleeper node is a ballast-top node (shared, as the seed's common nodes)
local top = m:select{ part = "ballast", plane = { point = { 0, 0, -0.135 }, normal = { 0, 0, 1 } } }
local sl = m:select{ set = "sleepers" }
T.eq(#(sl * top), #sl, "sleeper nodes lie in the ballast top surface")
T.eq(#sl, ns * (2 * c.seat + c.mid + 1), "sleeper node count")

-- ---- boundary conditions: where the reactions can act (gravity) -------------------------
-- Reactions are non-zero only at constrained DOFs.  Under gravity: the sum of reactions
-- equals the weight; end-plane nodes react only in x, side nodes only in y, apart from the
-- bottom (all) and the rigid rail nodes (all six).
m:gravity{ 0, 0, -9.81 }
local r = m:solve_static()
local fx, fy, fz = r:total_reaction()
T.near(fz, m.total_mass * 9.81, 1e-9, "vertical reactions carry the whole weight")
T.abs(fx, 0, 1e-6 * m.total_mass, "no net x reaction")
T.abs(fy, 0, 1e-6 * m.total_mass, "no net y reaction")
local bottom = m:select{ set = "bottom" }
T.eq(#bottom, (nx + 1) * (ny_soil + 1), "bottom set: one soil plane")
local zbot = -0.735 - 0.25 - 8.32
local bad_end, bad_side, some_x, some_y = 0, 0, 0, 0
for _, i in ipairs(m:select{ set = "ends" }:list()) do
  local _, y, z = m:node(i)
  if z > zbot + 1e-9 and z < 0 and math.abs(math.abs(y) - W) > 1e-9 then   -- not bottom/side/rail
    local rx, ry, rz = r:reaction(i)
    if math.abs(ry) > 1e-9 or math.abs(rz) > 1e-9 then bad_end = bad_end + 1 end
    if math.abs(rx) > 1 then some_x = some_x + 1 end
  end
end
for _, i in ipairs(m:select{ set = "sides" }:list()) do
  local x, _, z = m:node(i)
  if z > zbot + 1e-9 and x > 1e-9 and x < L - 1e-9 then                  -- not bottom/end
    local rx, ry, rz = r:reaction(i)
    if math.abs(rx) > 1e-9 or math.abs(rz) > 1e-9 then bad_side = bad_side + 1 end
    if math.abs(ry) > 1 then some_y = some_y + 1 end
  end
end
T.eq(bad_end, 0, "end-plane nodes are constrained in x only")
T.check(some_x > 10, "end planes carry longitudinal reactions (Poisson effect under gravity)")
T.eq(bad_side, 0, "side nodes are constrained in y only")
T.check(some_y > 10, "sides carry lateral reactions")
local ends = m:select{ set = "ends" }
T.eq(#ends, 2 * ((ny_soil + 1) * (nz_soil + 1) + (ny_ball + 1) * c.ballast + 2),
     "end planes: soil + ballast cross-section + the two rail junction nodes")
-- a free interior ballast node has no reaction
local mid = m:select{ near = { 3.25, 0, -0.4 } }[1]
T.eq(select(3, r:reaction(mid)), 0.0, "interior node: no reaction")
-- rigid rail nodes are fully fixed: zero displacement, non-zero reaction
local rn = m:select{ near = { -20, -0.75565, 0.06924 } }[1]
local ux, uy, uz, ra, rb, rc = r:u(rn)
T.eq(math.abs(ux) + math.abs(uy) + math.abs(uz) + math.abs(ra) + math.abs(rb) + math.abs(rc), 0.0,
     "rigid rail end fully constrained")

-- ---- mechanisms: one twist mode per sleeper unless the junction holds it ------------------
-- A sleeper whose nodes are held only through translations (solid nodes) can rotate about
-- its own axis at zero energy.  With beam_solid = "none" and no twist constraint the
-- rigid-body check must find exactly one mode per sleeper; the default fixes exactly that
-- DOF (ry); "curl" (rotations tied to the ballast's) and "fix" (the seed's) also hold it.
local m2 = track.ballasted{ resolution = 0.3, beam_solid = "none", fix_sleeper_twist = false }
T.raises(function() m2:solve_static() end, "11 rigid%-body modes", "11 twist modes with beam_solid = none")
for _, bs in ipairs{ "curl", "fix" } do
  local mb = track.ballasted{ resolution = 0.3, beam_solid = bs, fix_sleeper_twist = false }
  T.check(pcall(mb.solve_static, mb), "beam_solid = " .. bs .. ": no rigid-body modes")
end
-- Recuero: sleepers on translational springs, so the twist is fixed (default)
local m3 = track.recuero{ fix_sleeper_twist = false }
T.raises(function() m3:solve_static() end, "11 rigid%-body modes", "Recuero: 11 twist modes")

-- without rigid sections the rail ends are clamped (fix_rigid); the model stays sound
local m0 = track.ballasted{ resolution = 0.3, rigid_length = 0 }
T.eq(m0:mass_of("rigid_rail"), 0.0, "rigid_length = 0: no rigid rail")
T.check(pcall(m0.solve_static, m0), "rigid_length = 0: no rigid-body modes")

-- ---- unsupported sleeper ---------------------------------------------------------------
local mu, lu = track.ballasted{ resolution = 0.3, unsupported = { 6 } }
T.eq(mu:count("spring"), 10 * 2 * 3, "unsupported sleeper 6: its 6 pads removed")
T.eq(lu.pads, 60, "layout pad count")
local mr = track.recuero{ unsupported = { 6 } }
local mr0 = track.recuero{}
T.eq(mr0:count("spring") - mr:count("spring"), 2 * 2 + 4 + 1, "Recuero: the z supports of sleeper 6 removed, its pads kept")
mr:load{ nodes = { (track.probe.rail_above_sleeper(mr, 6)) }, force = { 0, 0, -100e3 } }
local rr = mr:solve_static()                    -- the hanging sleeper is held by its pads
T.check(select(3, rr:u(track.probe.sleeper_seat(mr, 6))) < 0, "Recuero: the unsupported sleeper hangs from the rail")

-- ---- Recuero model counts ---------------------------------------------------------------
local mrc, lr = track.recuero{}
T.eq(mrc:count("hex8"), 0, "Recuero: no continuum")
local nsn = 2 * lr.cells.seat + lr.cells.mid + 1
T.eq(mrc:count("spring"), 66 + 11 * 3 * nsn, "Recuero: pads + x/y/z supports at every sleeper node")
T.near(mrc:mass_of("sleeper"), 11 * 2750 * 513.8e-4 * 2.36, 1e-10, "Recuero sleeper mass")

-- ---- probes ---------------------------------------------------------------------------------
local i, x, y, z = track.probe.rail_above_sleeper(m, 6)
T.near(x, 3.25, 1e-12, "rail above sleeper 6: x")
T.near(y, -1.5113 / 2, 1e-12, "right rail at y = -gauge/2")
T.near(z, 0.06924, 1e-12, "rail axis height")
local _, xl, yl = track.probe.rail_above_sleeper(m, 6, "left")
T.near(yl, 1.5113 / 2, 1e-12, "left rail")
local _, xm = track.probe.rail_mid_span(m, 4)
T.near(xm, 0.5 * (3 + 4) * 0.65, 1e-12, "mid span 4 between sleepers 4 and 5")
local _, xb, yb, zb = track.probe.ballast_under_sleeper(m, 3)
T.near(xb, 1.3, 1e-12, "ballast probe under sleeper 3")
T.check(zb < -0.135 and zb > -0.735, "ballast probe inside the ballast")
local _, _, _, zs = track.probe.subgrade_under_sleeper(m, 3)
T.near(zs, -0.985, 1e-12, "subgrade probe at the subgrade top")
local pe = T.raises(function() track.probe.rail_above_sleeper(m, 12) end, "sleeper 12 out of range 1..11", "probe range")
T.check(pe and pe:find("test_track.lua:%d+:") ~= nil, "probe errors point at the caller: " .. tostring(pe))
T.raises(function() track.probe.rail_above_sleeper(m, 1, "middle") end, "rail must be", "probe rail name")
T.raises(function() track.probe.mid_slab(m) end, "no bridge", "bridge probe on a track")

-- ---- bad parameters: clear errors naming the field, at the caller's line ------------------
local function bad(p, pat, what, fn)
  local e = T.raises(function() (fn or track.ballasted)(p) end, pat, what)
  if e then T.check(e:find("test_track.lua:%d+:") ~= nil, what .. ": error points at the caller: " .. e) end
end
bad({ spacing = -0.65 }, "field 'spacing' must be > 0", "negative spacing")
bad({ length = -6.5 }, "field 'length' must be > 0", "negative length")
bad({ length = 6.5, spacing = 7 }, "'spacing' = 7 is larger than the track length 6.5", "spacing > track")
bad({ length = 6.4 }, "not a multiple of 'spacing'", "length not a multiple of spacing")
bad({ ballast = { depth = -0.6 } }, "field 'ballast.depth' must be > 0", "negative ballast depth")
bad({ ballast = { bottom_halfwidth = 1.0 } }, "ballast.bottom_halfwidth", "ballast narrower at its base")
bad({ sleeper = { length = 1.2 } }, "sleeper.length", "sleeper shorter than the gauge")
bad({ rail = { E = "steel" } }, "field 'rail.E' must be a finite number", "non-numeric modulus")
bad({ subgrade = { nu = 0.5 } }, "subgrade.nu", "incompressible nu")
bad({ speeed = 30 }, "unknown parameter 'speeed'", "typo in a key")
bad({ rail = { EE = 1 } }, "unknown parameter 'EE'", "typo in a nested key")
bad({ unsupported = { 12 } }, "'unsupported'%[1%] = 12", "unsupported sleeper out of range")
bad({ mesh = { per_bay = 0 } }, "mesh.per_bay", "zero cells")
bad({ hex = "quad" }, "field 'hex'", "unknown hex variant")
bad({ beam_solid = "glue" }, "field 'beam_solid'", "unknown junction rule")
bad({ support = { kz = -1 } }, "field 'support.kz' must be > 0", "negative support stiffness", track.recuero)
bad({ spacing = 0 }, "field 'spacing' must be > 0", "zero spacing", track.recuero)
bad({ modulus = "bulk" }, "field 'modulus'", "support_stiffness modulus", track.support_stiffness)

-- ---- support stiffness: the 2:1 integral against its closed form -------------------------
-- One layer, no cap on the spacing: 1/k = ln[(w + z)(l) / (w (l + z))] / (E (l - w)) for
-- A = (w + z)(l + z) (spread 0.5, both sides).
local w, l, E, H = 0.2, 2.4, 1e8, 0.5
local kc = E * (l - w) / math.log((w + H) * l / (w * (l + H)))
local kn = track.support_stiffness{ ballast = { E = E, depth = H }, subballast = { depth = 0 },
                                    subgrade = { depth = 0 }, width = w, sleeper_length = l,
                                    spacing = 10, steps = 20000 }
T.near(kn, kc, 1e-6, "2:1 support stiffness vs closed form")

T.done()
