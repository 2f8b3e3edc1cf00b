-- ballast.track: parametric builders for the seed's track models (dissertation Ch. 2-3,
-- Table I, Appendix A) and named probes that locate the nodes the seed reports.
--
--   local track = require "ballast.track"
--   local model, layout = track.ballasted{ unsupported = {6} }   -- seed Table I defaults
--   local n, x, y, z = track.probe.rail_above_sleeper(model, 6)
--
-- track.ballasted{}  rails (Timoshenko beams) + rigid rail ends, sleepers (beams) whose
--                    nodes are the ballast top nodes, x/y/z pad spring-dampers, trapezoidal
--                    ballast, subballast, subgrade (hex blocks); seed boundary conditions.
-- track.recuero{}    the same rails, sleepers and pads on discrete spring-dampers to ground
--                    (Recuero's model, seed Fig. 5), no continuum.
-- track.support_stiffness{}  per-sleeper support stiffness of the layers (2:1 load spread),
--                    used as the Recuero default and in the beam-on-elastic-foundation check.
-- track.probe.*      rail/ballast/subgrade/bridge probe nodes by meaning.
-- Coordinates: x along the track (0 = start of the flexible rail), y lateral, z up; the
-- ballast top is at z = -0.135 and the rail axis at z = 0.06924 as in Appendix A.  SI units.
-- Rail sides (docs/api/track.md "Rail sides", the one convention of ballast): y points to
-- the left of a vehicle running towards +x, so the right rail is at y = -gauge/2.  Every
-- builder numbers the right rail's elements and pads before the left's, in a fixed order
-- (no pairs() over string keys), so a model is the same in every process.
-- Geometry, boundary conditions and the estimate are derived in docs/theory/track.md.
local ballast = require "ballast"

local M = { probe = {} }
local layouts = setmetatable({}, { __mode = "k" })   -- model -> layout (ephemeron)

-- ---- parameter handling ----------------------------------------------------------------

local PARAM = {}                                      -- marker of user-parameter errors

-- Raise a parameter error; the public entry point re-raises it at the user's line.
local function perr(fmt, ...)
  error(setmetatable({ msg = string.format(fmt, ...) }, PARAM), 0)
end
M._perr = perr

-- Run impl(p) and turn parameter errors into error(msg, 3) at the caller of `fn`.
local function guarded(impl, p)
  local res = table.pack(pcall(impl, p))
  if res[1] then return table.unpack(res, 2, res.n) end
  local e = res[2]
  if getmetatable(e) == PARAM then error(e.msg, 3) end
  error(e, 0)
end
M._guarded = guarded

-- Merge user table u over defaults d (both flat, or d's table-valued fields merged one level
-- deeper with the name prefix); unknown keys are errors naming fn and the key.
local function merge(u, d, fn)
  if u ~= nil and type(u) ~= "table" then perr("%s: expected a table of parameters, got %s", fn, type(u)) end
  u = u or {}
  local keys = {}
  for k in pairs(d) do keys[#keys + 1] = k end
  table.sort(keys)
  local ok, e = pcall(ballast.checkopts, u, keys, fn, 0)
  if not ok then perr("%s", tostring(e)) end
  local r = {}
  for k, v in pairs(d) do
    if type(v) == "table" and v.__group then
      local sub = {}
      for kk, vv in pairs(v) do if kk ~= "__group" then sub[kk] = vv end end
      r[k] = merge(u[k], sub, fn .. "." .. k)
    elseif u[k] ~= nil then r[k] = u[k] else r[k] = v end
  end
  return r
end
M._merge = merge

-- A group of defaults (a nested parameter table such as rail = {...}).
local function group(t) t.__group = true; return t end
M._group = group

local function num(v, name, fn)
  if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then
    perr("%s: field '%s' must be a finite number, got %s", fn, name, tostring(v))
  end
  return v
end
local function pos(v, name, fn)
  num(v, name, fn)
  if not (v > 0) then perr("%s: field '%s' must be > 0, got %g", fn, name, v) end
  return v
end
local function nonneg(v, name, fn)
  num(v, name, fn)
  if v < 0 then perr("%s: field '%s' must be >= 0, got %g", fn, name, v) end
  return v
end
local function count(v, name, fn)
  if math.type(v) ~= "integer" and not (type(v) == "number" and v == math.floor(v)) then
    perr("%s: field '%s' must be an integer, got %s", fn, name, tostring(v))
  end
  if v < 1 then perr("%s: field '%s' must be >= 1, got %d", fn, name, v) end
  return math.tointeger(v)
end
M._pos, M._nonneg, M._num, M._count = pos, nonneg, num, count

-- Validate a material group {E, nu, rho, beta}.
local function check_material(t, name, fn)
  pos(t.E, name .. ".E", fn)
  num(t.nu, name .. ".nu", fn)
  if not (t.nu > -1 and t.nu < 0.5) then perr("%s: field '%s.nu' must be in (-1, 0.5), got %g", fn, name, t.nu) end
  nonneg(t.rho, name .. ".rho", fn)
  nonneg(t.beta, name .. ".beta", fn)
end
M._check_material = check_material

-- Cells after applying the resolution factor (never below lo).
local function cells(n, res, lo) return math.max(lo or 1, math.floor(n * res + 0.5)) end
M._cells = cells

-- ---- seed data (Table I, Appendix A) ---------------------------------------------------

-- Saint-Venant torsion constant of a solid rectangle a x b, a >= b (Roark & Young,
-- Formulas for Stress and Strain, 7th ed., Table 10.7 case 4).
local function rect_J(a, b)
  if a < b then a, b = b, a end
  return a * b ^ 3 * (1 / 3 - 0.21 * (b / a) * (1 - b ^ 4 / (12 * a ^ 4)))
end
-- Rail torsion constant from the Appendix A I-section (SECDATA 0.1524, 0.07, 0.19, 0.0165,
-- 0.045, 0.0175: foot 152.4 x 16.5, head 70 x 45, web 17.5 mm): sum of its rectangles.
local RAIL_J = rect_J(0.1524, 0.0165) + rect_J(0.07, 0.045) + rect_J(0.19 - 0.0165 - 0.045, 0.0175)
-- Sleeper: the Appendix A trapezoid (0.27/0.18 wide, 0.22 high) as a 0.225 x 0.22 rectangle.
local SLEEPER_J = rect_J(0.225, 0.22)
M._RAIL_J, M._SLEEPER_J = RAIL_J, SLEEPER_J

local function rail_defaults()
  return group{ E = 210e9, nu = 0.3, rho = 7700, beta = 1e-6, A = 64.5e-4, Iyy = 2010e-8,
                Izz = 326e-8, J = RAIL_J, k = 0.34, z = 0.06924, rigid_E = 210e10 }
end
local function sleeper_defaults(len)
  return group{ E = 64e9, nu = 0.25, rho = 2750, beta = 10e-4, A = 513.8e-4, Iyy = 25735e-8,
                Izz = 18907e-8, J = SLEEPER_J, k = 0.83, length = len }
end
M._rail_defaults, M._sleeper_defaults = rail_defaults, sleeper_defaults

local function check_beam_group(t, name, fn)
  check_material(t, name, fn)
  for _, f in ipairs{ "A", "Iyy", "Izz", "J", "k" } do pos(t[f], name .. "." .. f, fn) end
end
M._check_beam_group = check_beam_group

-- ---- generic structured column mesher -------------------------------------------------
-- The substructure is a tensor grid: x nodes (uniform dx), y intervals {y0, y1, n}, and z
-- rows between z-lines that may vary linearly in x inside a region (the inclined slab).
-- Each cell gets a material from g.mat(xc, yc, zc, row) (nil = void); consecutive cells
-- of one material inside a region become one block, so all faces conform.

-- Blocks of one region [xa, xb] (x node indices ia..ib), y interval yi, z row j.
local function region_blocks(m, g, reg, yi, j)
  local y0, y1, ny = yi[1], yi[2], yi[3]
  local run_mat, run_i0
  local function flush(i_end)
    if not run_mat then return end
    local xa, xb = g.x[run_i0], g.x[i_end]
    local la, lb = reg.lines(xa), reg.lines(xb)
    local zt_a, zb_a, zt_b, zb_b = la[j], la[j + 1], lb[j], lb[j + 1]
    m:block{ corners = {
      { xa, y0, zb_a }, { xb, y0, zb_b }, { xb, y1, zb_b }, { xa, y1, zb_a },
      { xa, y0, zt_a }, { xb, y0, zt_b }, { xb, y1, zt_b }, { xa, y1, zt_a } },
      n = { i_end - run_i0, ny, 1 }, material = run_mat, part = run_mat }
    g.nblocks = (g.nblocks or 0) + 1
  end
  for i = reg.i0, reg.i1 - 1 do
    local xc = 0.5 * (g.x[i] + g.x[i + 1])
    local lc = reg.lines(xc)
    local mat = g.mat(xc, 0.5 * (y0 + y1), 0.5 * (lc[j] + lc[j + 1]), j, reg)
    if mat ~= run_mat then
      flush(i)
      run_mat, run_i0 = mat, i
    end
  end
  flush(reg.i1)
end

local function mesh_columns(m, g)
  for _, reg in ipairs(g.regions) do
    for _, yi in ipairs(g.y) do
      for j = 1, g.nrows do region_blocks(m, g, reg, yi, j) end
    end
  end
end
M._mesh_columns = mesh_columns

-- z-lines (top to bottom) for layers {{thickness, cells, ratio}, ...} below z0; ratio =
-- bottom cell / top cell of that layer (geometric grading, 1 = uniform).
local function zlines(z0, layers)
  local z, out = z0, { z0 }
  for _, L in ipairs(layers) do
    local t, n, r = L[1], L[2], L[3] or 1
    local q = (n > 1 and r ~= 1) and r ^ (1 / (n - 1)) or 1
    local s = (q == 1) and t / n or t * (1 - q) / (1 - q ^ n)
    local zz = z
    for k = 1, n do
      zz = zz - s * q ^ (k - 1)
      out[#out + 1] = (k == n) and (z - t) or zz
    end
    z = z - t
  end
  return out
end
M._zlines = zlines

-- The ballast prism over [0, L]: trapezoid of top half-width bt, bottom half-width bb,
-- from z = top down to z = top - depth, split at the sleeper ends and the rails.
local function mesh_ballast(m, L, nx, b, ls2, g2, ny)
  local top, bot = b.top, b.top - b.depth
  local function blk(yb0, yt0, yb1, yt1, n)
    m:block{ corners = {
      { 0, yb0, bot }, { L, yb0, bot }, { L, yb1, bot }, { 0, yb1, bot },
      { 0, yt0, top }, { L, yt0, top }, { L, yt1, top }, { 0, yt1, top } },
      n = { nx, n, ny.ballast }, material = "ballast", part = "ballast" }
  end
  blk(-b.bottom_halfwidth, -b.top_halfwidth, -ls2, -ls2, ny.shoulder)
  blk(-ls2, -ls2, -g2, -g2, ny.seat)
  blk(-g2, -g2, g2, g2, ny.mid)
  blk(g2, g2, ls2, ls2, ny.seat)
  blk(ls2, ls2, b.bottom_halfwidth, b.top_halfwidth, ny.shoulder)
end
M._mesh_ballast = mesh_ballast

-- ---- track superstructure: rails, sleepers, pads ---------------------------------------

local function add_catalogue(m, p, hex)
  local r, s = p.rail, p.sleeper
  m:material{ name = "rail", E = r.E, nu = r.nu, rho = r.rho, beta = r.beta }
  m:material{ name = "rigid_rail", E = r.rigid_E, nu = r.nu, rho = r.rho, beta = r.beta }
  m:material{ name = "sleeper", E = s.E, nu = s.nu, rho = s.rho, beta = s.beta }
  -- local y horizontal, so Iyy (Table I's larger value) is the vertical-bending inertia
  m:section{ name = "rail", A = r.A, Iyy = r.Iyy, Izz = r.Izz, J = r.J, k = r.k, orient = { 0, 1, 0 } }
  m:section{ name = "sleeper", A = s.A, Iyy = s.Iyy, Izz = s.Izz, J = s.J, k = s.k, orient = { 1, 0, 0 } }
  for _, name in ipairs{ "rail", "rigid_rail", "sleeper", "fastener" } do m:part{ name = name } end
  if hex then
    for _, name in ipairs(hex.parts) do m:part{ name = name, hex = hex.variant } end
  end
end
M._add_catalogue = add_catalogue

-- Node indices of a beam selection ordered by coordinate `axis` (1 x, 2 y).
local function ordered(m, sel, axis)
  local list = sel:list()
  local key = {}
  for _, i in ipairs(list) do key[i] = select(axis, m:node(i)) end
  table.sort(list, function(a, b) return key[a] < key[b] end)
  local xs = {}
  for k, i in ipairs(list) do xs[k] = key[i] end
  return list, xs
end
M._ordered = ordered

-- Rails: rigid ends [-Lr, 0] and [L, L + Lr] (one element each, fully fixed when
-- fix_rigid; with Lr = 0 the rail ends themselves are fixed), flexible [0, L] in nel
-- elements.  Returns {right=..., left=...} with ordered
-- node lists of the flexible rails (right rail at y = -g/2).
local function add_rails(m, L, nel, g2, zr, Lr, fix_rigid)
  local rails = {}
  for _, side in ipairs{ { "right", -g2 }, { "left", g2 } } do
    local y = side[2]
    local rig = {}
    if Lr > 0 then
      rig[1] = m:beam{ from = { -Lr, y, zr }, to = { 0, y, zr }, n = 1, section = "rail",
                       material = "rigid_rail", part = "rigid_rail" }
      rig[2] = m:beam{ from = { L, y, zr }, to = { L + Lr, y, zr }, n = 1, section = "rail",
                       material = "rigid_rail", part = "rigid_rail" }
    end
    local sel = m:beam{ from = { 0, y, zr }, to = { L, y, zr }, n = nel, section = "rail",
                        material = "rail", part = "rail" }
    local nodes, xs = ordered(m, sel, 1)
    rails[side[1]] = { nodes = nodes, x = xs, y = y }
    if Lr > 0 and fix_rigid then
      for _, s in ipairs(rig) do m:fix{ nodes = s, dof = "all" } end
    elseif fix_rigid then                    -- no rigid sections: clamp the rail ends
      m:fix{ nodes = { nodes[1], nodes[#nodes] }, dof = "all" }
    end
  end
  return rails
end
M._add_rails = add_rails

-- Sleepers along y at the given x, z; segments [-ls/2,-g/2], [-g/2,g/2], [g/2,ls/2] with
-- nseat, nmid, nseat elements.  Returns a list of ordered node lists.
local function add_sleepers(m, xs, z, ls2, g2, nseat, nmid)
  local out = {}
  for k, x in ipairs(xs) do
    local sel = m:beam{ from = { x, -ls2, z }, to = { x, -g2, z }, n = nseat, section = "sleeper",
                        material = "sleeper", part = "sleeper" }
    sel = sel + m:beam{ from = { x, -g2, z }, to = { x, g2, z }, n = nmid, section = "sleeper",
                        material = "sleeper", part = "sleeper" }
    sel = sel + m:beam{ from = { x, g2, z }, to = { x, ls2, z }, n = nseat, section = "sleeper",
                        material = "sleeper", part = "sleeper" }
    local nodes, ys = ordered(m, sel, 2)
    out[k] = { nodes = nodes, y = ys, x = x }
  end
  return out
end
M._add_sleepers = add_sleepers

-- Index of the entry of the ordered coordinate list xs nearest to x.
local function nearest_in(xs, x)
  local best, bd = 1, math.huge
  for k, v in ipairs(xs) do
    local d = math.abs(v - x)
    if d < bd then best, bd = k, d end
  end
  return best, bd
end
M._nearest_in = nearest_in

-- The rails in the order every builder numbers them (right first).
local RAIL_SIDES = { "right", "left" }
M._RAIL_SIDES = RAIL_SIDES

-- Pads: x/y/z spring-dampers between the rail node above each supported sleeper and the
-- sleeper's rail-seat node.  Returns the number of springs.
local function add_pads(m, rails, sleepers, pad, unsupported)
  local skip = {}
  for _, k in ipairs(unsupported) do skip[k] = true end
  local n = 0
  for k, s in ipairs(sleepers) do
    if not skip[k] then
      -- a fixed order (right, then left): pairs() over the string keys would follow the
      -- per-process hash seed and number the pads differently in every run (issue 13)
      for _, side in ipairs(RAIL_SIDES) do
        local rn = rails[side]
        local ir, dr = nearest_in(rn.x, s.x)
        local is, ds = nearest_in(s.y, rn.y)
        if dr > 1e-6 or ds > 1e-6 then
          error(string.format("track: no rail/sleeper node at sleeper %d (x = %g)", k, s.x))
        end
        for _, d in ipairs{ "x", "y", "z" } do
          m:spring{ a = rn.nodes[ir], b = s.nodes[is], k = pad.k, c = pad.c, dir = d, part = "fastener" }
          n = n + 1
        end
      end
    end
  end
  return n
end
M._add_pads = add_pads

-- Fix the twist of beams whose nodes are otherwise held only through translations (a
-- sleeper on translational springs, or on solid nodes with beam_solid = "none"): its
-- rotation about its own axis is a zero-energy mode (docs/theory/track.md section 3).
local function fix_twist(m, lists, dof)
  local all = {}
  for _, s in ipairs(lists) do for _, i in ipairs(s.nodes) do all[#all + 1] = i end end
  if #all > 0 then m:fix{ nodes = all, dof = dof } end
end
M._fix_twist = fix_twist

local function check_unsupported(list, n, fn)
  if type(list) ~= "table" then perr("%s: field 'unsupported' must be a table of sleeper numbers", fn) end
  for i, k in ipairs(list) do
    if math.type(k) ~= "integer" or k < 1 or k > n then
      perr("%s: field 'unsupported'[%d] = %s is not a sleeper number 1..%d", fn, i, tostring(k), n)
    end
  end
end
M._check_unsupported = check_unsupported

-- Sleeper count and flexible length from {sleepers, spacing, length}.
local function track_length(p, fn)
  pos(p.spacing, "spacing", fn)
  if p.length ~= nil then pos(p.length, "length", fn) end
  if p.sleepers ~= nil then count(p.sleepers, "sleepers", fn) end
  local L = p.length or (p.sleepers - 1) * p.spacing
  if p.spacing > L + 1e-12 then
    perr("%s: field 'spacing' = %g is larger than the track length %g", fn, p.spacing, L)
  end
  local nb = L / p.spacing
  if math.abs(nb - math.floor(nb + 0.5)) > 1e-6 then
    perr("%s: field 'length' = %g is not a multiple of 'spacing' = %g", fn, L, p.spacing)
  end
  nb = math.floor(nb + 0.5)
  if p.sleepers ~= nil and p.length ~= nil and p.sleepers ~= nb + 1 then
    perr("%s: fields 'sleepers' = %d and 'length' / 'spacing' + 1 = %d disagree", fn, p.sleepers, nb + 1)
  end
  return L, nb + 1
end
M._track_length = track_length

-- ---- track.ballasted ------------------------------------------------------------------

local function ballasted_defaults()
  return {
    sleepers = 11, spacing = 0.65, length = false, rigid_length = 20, fix_rigid = true,
    gauge = 1.5113, unsupported = {}, resolution = 1, hex = "incompatible", sides = true,
    fix_sleeper_twist = true, beam_solid = "none",
    rail = rail_defaults(), sleeper = sleeper_defaults(2.36),
    pad = group{ k = 26.5e7, c = 4.6e4 },
    ballast = group{ E = 260e6, nu = 0.3, rho = 1300, beta = 12e-4, top = -0.135, depth = 0.6,
                     top_halfwidth = 1.46, bottom_halfwidth = 2.16 },
    subballast = group{ E = 200e6, nu = 0.35, rho = 1850, beta = 15e-4, depth = 0.25 },
    subgrade = group{ E = 200e6, nu = 0.35, rho = 1850, beta = 15e-4, depth = 8.32, grading = 4 },
    soil_halfwidth = 6.65,
    mesh = group{ per_bay = 3, rail_per_bay = false, mid = 4, seat = 2, shoulder = 2, outer = 7,
                  ballast = 6, subballast = 2, subgrade = 8 },
  }
end

-- A model with the beam-solid junction rule p.beam_solid ("none", the default here: the
-- beam rotations are left to the beams, whose every node is a solid node, and only the
-- one zero-energy mode - the twist about the beam's axis - is fixed; "curl": rotations tied
-- to the local rotation of the solid; "fix": the seed's APDL practice of fixing all the
-- rotations of the common nodes).  docs/theory/track.md section 3 compares them.
local function new_model(p, fn)
  local bs = p.beam_solid
  if bs ~= "curl" and bs ~= "fix" and bs ~= "none" then
    perr("%s: field 'beam_solid' must be \"curl\", \"fix\" or \"none\", got %s", fn, tostring(bs))
  end
  return ballast.model{ beam_solid = bs }
end
M._new_model = new_model

-- Common validation of the cross-section; returns half sleeper length, half gauge.
local function check_section(p, fn)
  pos(p.gauge, "gauge", fn)
  pos(p.sleeper.length, "sleeper.length", fn)
  nonneg(p.rigid_length, "rigid_length", fn)
  pos(p.resolution, "resolution", fn)
  check_beam_group(p.rail, "rail", fn)
  check_beam_group(p.sleeper, "sleeper", fn)
  num(p.rail.z, "rail.z", fn)
  pos(p.rail.rigid_E, "rail.rigid_E", fn)
  nonneg(p.pad.k, "pad.k", fn)
  nonneg(p.pad.c, "pad.c", fn)
  local g2, ls2 = p.gauge / 2, p.sleeper.length / 2
  if ls2 <= g2 then
    perr("%s: field 'sleeper.length' = %g must exceed the gauge %g", fn, p.sleeper.length, p.gauge)
  end
  return ls2, g2
end
M._check_section = check_section

local function check_layers(p, fn, ls2)
  local b = p.ballast
  check_material(b, "ballast", fn)
  num(b.top, "ballast.top", fn)
  pos(b.depth, "ballast.depth", fn)
  pos(b.top_halfwidth, "ballast.top_halfwidth", fn)
  pos(b.bottom_halfwidth, "ballast.bottom_halfwidth", fn)
  if b.top_halfwidth <= ls2 then
    perr("%s: field 'ballast.top_halfwidth' = %g must exceed half the sleeper length %g", fn, b.top_halfwidth, ls2)
  end
  if b.bottom_halfwidth < b.top_halfwidth then
    perr("%s: field 'ballast.bottom_halfwidth' = %g is less than 'ballast.top_halfwidth' = %g", fn,
         b.bottom_halfwidth, b.top_halfwidth)
  end
  check_material(p.subballast, "subballast", fn)
  pos(p.subballast.depth, "subballast.depth", fn)
  check_material(p.subgrade, "subgrade", fn)
  pos(p.subgrade.depth, "subgrade.depth", fn)
  pos(p.soil_halfwidth, "soil_halfwidth", fn)
  if p.soil_halfwidth < b.bottom_halfwidth then
    perr("%s: field 'soil_halfwidth' = %g is less than 'ballast.bottom_halfwidth' = %g", fn,
         p.soil_halfwidth, b.bottom_halfwidth)
  end
  if p.hex ~= "full" and p.hex ~= "incompatible" and p.hex ~= "tbw" then
    perr("%s: field 'hex' = %s must be \"full\", \"incompatible\" or \"tbw\"", fn, tostring(p.hex))
  end
end

-- Mesh cell counts after the resolution factor.
local function mesh_counts(p, fn)
  local me, r = p.mesh, p.resolution
  for _, f in ipairs{ "per_bay", "mid", "seat", "shoulder", "outer", "ballast", "subballast", "subgrade" } do
    count(me[f], "mesh." .. f, fn)
  end
  if me.rail_per_bay then count(me.rail_per_bay, "mesh.rail_per_bay", fn) end
  local mid = cells(me.mid, r, 2)
  if mid % 2 == 1 then mid = mid + 1 end            -- keep a node line on the track axis
  return { per_bay = cells(me.per_bay, r), rail_per_bay = me.rail_per_bay or cells(me.per_bay, r),
           mid = mid, seat = cells(me.seat, r), shoulder = cells(me.shoulder, r),
           outer = cells(me.outer, r), ballast = cells(me.ballast, r), subballast = cells(me.subballast, r),
           subgrade = cells(me.subgrade, r) }
end
M._mesh_counts = mesh_counts

-- Substructure boundary conditions of the seed: ends x = x0, x1 constrained in x, bottom
-- fixed, sides y = +-W constrained in y.  Returns the selections.
local function substructure_bc(m, x0, x1, zbot, W, sides)
  local ends = m:select{ plane = { point = { x0, 0, 0 }, normal = { 1, 0, 0 } } }
             + m:select{ plane = { point = { x1, 0, 0 }, normal = { 1, 0, 0 } } }
  m:fix{ nodes = ends, dof = "ux" }
  local bottom = m:select{ plane = { point = { 0, 0, zbot }, normal = { 0, 0, 1 } } }
  m:fix{ nodes = bottom, dof = "u" }
  local side
  if sides then
    side = m:select{ plane = { point = { 0, W, 0 }, normal = { 0, 1, 0 } } }
         + m:select{ plane = { point = { 0, -W, 0 }, normal = { 0, 1, 0 } } }
    m:fix{ nodes = side, dof = "uy" }
  end
  m:set("ends", ends)
  m:set("bottom", bottom)
  if side then m:set("sides", side) end
  return ends, bottom, side
end
M._substructure_bc = substructure_bc

-- Named node sets every builder stores (rails for the nodal elimination, sleepers).
local function store_sets(m, rails, sleepers)
  local all, r, l = {}, {}, {}
  for _, i in ipairs(rails.right.nodes) do all[#all + 1] = i; r[#r + 1] = i end
  for _, i in ipairs(rails.left.nodes) do all[#all + 1] = i; l[#l + 1] = i end
  m:set("rail", m:select{ among = all })
  m:set("rail_right", m:select{ among = r })
  m:set("rail_left", m:select{ among = l })
  local sl = {}
  for _, s in ipairs(sleepers) do for _, i in ipairs(s.nodes) do sl[#sl + 1] = i end end
  m:set("sleepers", m:select{ among = sl })
end
M._store_sets = store_sets

local function ballasted_impl(u)
  local fn = "track.ballasted"
  local p = merge(u, ballasted_defaults(), fn)
  if p.length == false then p.length = nil end
  if u and u.length ~= nil and u.sleepers == nil then p.sleepers = nil end
  local L, ns = track_length(p, fn)
  local ls2, g2 = check_section(p, fn)
  check_layers(p, fn, ls2)
  check_unsupported(p.unsupported, ns, fn)
  local c = mesh_counts(p, fn)
  local nb = ns - 1
  local nx = nb * c.per_bay
  local m = new_model(p, fn)
  add_catalogue(m, p, { parts = { "ballast", "subballast", "subgrade" }, variant = p.hex })
  for _, f in ipairs{ "ballast", "subballast", "subgrade" } do
    local t = p[f]
    m:material{ name = f, E = t.E, nu = t.nu, rho = t.rho, beta = t.beta }
  end
  -- substructure
  local b = p.ballast
  local A = b.top - b.depth
  local W, Bb = p.soil_halfwidth, b.bottom_halfwidth
  mesh_ballast(m, L, nx, b, ls2, g2, c)
  local x = {}
  for i = 0, nx do x[i + 1] = L * i / nx end
  local lines = zlines(A, { { p.subballast.depth, c.subballast }, { p.subgrade.depth, c.subgrade, p.subgrade.grading } })
  local y = {}
  if W > Bb + 1e-9 then y[#y + 1] = { -W, -Bb, c.outer } end
  y[#y + 1] = { -Bb, -ls2, c.shoulder }
  y[#y + 1] = { -ls2, -g2, c.seat }
  y[#y + 1] = { -g2, g2, c.mid }
  y[#y + 1] = { g2, ls2, c.seat }
  y[#y + 1] = { ls2, Bb, c.shoulder }
  if W > Bb + 1e-9 then y[#y + 1] = { Bb, W, c.outer } end
  local nsb = c.subballast
  mesh_columns(m, { x = x, y = y, nrows = #lines - 1,
    regions = { { i0 = 1, i1 = nx + 1, lines = function() return lines end } },
    mat = function(_, _, _, j) return j <= nsb and "subballast" or "subgrade" end })
  -- superstructure
  local rails = add_rails(m, L, nb * c.rail_per_bay, g2, p.rail.z, p.rigid_length, p.fix_rigid)
  local sx = {}
  for k = 1, ns do sx[k] = (k - 1) * p.spacing end
  local sleepers = add_sleepers(m, sx, b.top, ls2, g2, c.seat, c.mid)
  local npad = add_pads(m, rails, sleepers, p.pad, p.unsupported)
  substructure_bc(m, 0, L, lines[#lines], W, p.sides)
  if p.fix_sleeper_twist then fix_twist(m, sleepers, "ry") end
  store_sets(m, rails, sleepers)
  local layout = {
    kind = "ballasted", model = m, params = p, length = L, spacing = p.spacing, sleeper_x = sx,
    rails = rails, sleepers = sleepers, gauge = p.gauge, rail_z = p.rail.z, top = b.top,
    ballast_bottom = A, subgrade_top = A - p.subballast.depth, bottom = lines[#lines],
    halfwidth = W, pads = npad, cells = c, unsupported = p.unsupported,
  }
  layouts[m] = layout
  return m, layout
end

--- Build the seed's verification track (Table I, Appendix A cross-section).
function M.ballasted(p)
  local m, lay = guarded(ballasted_impl, p)   -- not a tail call: error levels count this frame
  return m, lay
end

-- ---- track.support_stiffness ------------------------------------------------------------

local function support_defaults()
  return { ballast = group{ E = 260e6, depth = 0.6 }, subballast = group{ E = 200e6, depth = 0.25 },
           subgrade = group{ E = 200e6, depth = 8.32 }, sleeper_length = 2.36, width = 0.65 / 3,
           spacing = 0.65, spread = 0.5, modulus = "young", nu = false, steps = 2000 }
end

-- Support stiffness [N/m] of one sleeper on the layers: the sleeper footprint
-- (sleeper_length x width) spreads with depth at `spread` horizontal per vertical on each
-- side (0.5 = the 2:1 method), capped along the track at the sleeper spacing (neighbouring
-- sleepers load the same soil); each slice compresses with the layer's Young's modulus
-- ("young", laterally free) or constrained modulus ("oedometric", laterally confined):
--   1/k = integral_0^H dz / (E_i(z) A(z)),  A(z) = min(w + 2 s z, a) (l + 2 s z).
local function support_impl(u)
  local fn = "track.support_stiffness"
  local p = merge(u, support_defaults(), fn)
  for _, f in ipairs{ "sleeper_length", "width", "spacing" } do pos(p[f], f, fn) end
  nonneg(p.spread, "spread", fn)
  local layers = {}
  for _, f in ipairs{ "ballast", "subballast", "subgrade" } do
    pos(p[f].E, f .. ".E", fn)
    nonneg(p[f].depth, f .. ".depth", fn)
    local E = p[f].E
    if p.modulus == "oedometric" then
      local nu = p.nu and p.nu[f] or 0.3
      E = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
    elseif p.modulus ~= "young" then
      perr("%s: field 'modulus' must be \"young\" or \"oedometric\", got %s", fn, tostring(p.modulus))
    end
    layers[#layers + 1] = { p[f].depth, E }
  end
  local flex, z0 = 0, 0
  for _, L in ipairs(layers) do
    local n = math.max(1, math.floor(p.steps * L[1] / 10 + 0.5))
    local dz = L[1] / n
    for k = 1, n do
      local z = z0 + (k - 0.5) * dz                    -- midpoint rule
      local a = math.min(p.width + 2 * p.spread * z, p.spacing)
      local l = p.sleeper_length + 2 * p.spread * z
      flex = flex + dz / (L[2] * a * l)
    end
    z0 = z0 + L[1]
  end
  return 1 / flex
end

--- Support stiffness of a sleeper on layered soil (2:1 load spread), N/m per sleeper.
function M.support_stiffness(p)
  local k = guarded(support_impl, p)
  return k
end

-- ---- track.recuero -----------------------------------------------------------------------

local function recuero_defaults()
  return {
    sleepers = 11, spacing = 0.65, length = false, rigid_length = 20, fix_rigid = true,
    gauge = 1.5113, unsupported = {}, resolution = 1, fix_sleeper_twist = true,
    rail = rail_defaults(), sleeper = sleeper_defaults(2.36),
    pad = group{ k = 26.5e7, c = 4.6e4 },
    support = group{ kz = false, cz = 5e4, kx = false, ky = false, cx = false, cy = false,
                     at = "nodes" },
    ballast_top = -0.135,
    mesh = group{ per_bay = 3, rail_per_bay = false, mid = 4, seat = 2 },
  }
end

-- Springs to ground under one sleeper: total stiffness k [N/m] and damping c, shared by
-- the sleeper nodes in proportion to their tributary length ("nodes"), or half under each
-- rail seat ("rail_seats").
local function sleeper_supports(m, s, g2, dir, k, c, at)
  local n = #s.nodes
  local w = {}
  if at == "rail_seats" then
    for j = 1, n do w[j] = (math.abs(math.abs(s.y[j]) - g2) < 1e-9) and 0.5 or 0 end
  else
    local Ls = s.y[n] - s.y[1]
    for j = 1, n do
      local lo = (j > 1) and 0.5 * (s.y[j] - s.y[j - 1]) or 0
      local hi = (j < n) and 0.5 * (s.y[j + 1] - s.y[j]) or 0
      w[j] = (lo + hi) / Ls
    end
  end
  local cnt = 0
  for j = 1, n do
    if w[j] > 0 then
      m:spring{ a = s.nodes[j], ground = true, k = k * w[j], c = c * w[j], dir = dir, part = "support" }
      cnt = cnt + 1
    end
  end
  return cnt
end

local function recuero_impl(u)
  local fn = "track.recuero"
  local p = merge(u, recuero_defaults(), fn)
  if p.length == false then p.length = nil end
  if u and u.length ~= nil and u.sleepers == nil then p.sleepers = nil end
  local L, ns = track_length(p, fn)
  local ls2, g2 = check_section(p, fn)
  check_unsupported(p.unsupported, ns, fn)
  local su = p.support
  if su.at ~= "nodes" and su.at ~= "rail_seats" then
    perr("%s: field 'support.at' must be \"nodes\" or \"rail_seats\", got %s", fn, tostring(su.at))
  end
  local kz = su.kz or support_impl{ sleeper_length = p.sleeper.length, spacing = p.spacing,
                                    width = p.spacing / 3 }
  pos(kz, "support.kz", fn)
  local kx, ky = su.kx or kz, su.ky or kz
  local cz = su.cz
  local cx, cy = su.cx or cz, su.cy or cz
  for _, f in ipairs{ { kx, "kx" }, { ky, "ky" } } do pos(f[1], "support." .. f[2], fn) end
  for _, f in ipairs{ { cz, "cz" }, { cx, "cx" }, { cy, "cy" } } do nonneg(f[1], "support." .. f[2], fn) end
  local me, r = p.mesh, p.resolution
  for _, f in ipairs{ "per_bay", "mid", "seat" } do count(me[f], "mesh." .. f, fn) end
  local c = { per_bay = cells(me.per_bay, r), mid = cells(me.mid, r, 2), seat = cells(me.seat, r) }
  c.rail_per_bay = me.rail_per_bay or c.per_bay
  local m = ballast.model()
  add_catalogue(m, p, nil)
  m:part{ name = "support" }
  local rails = add_rails(m, L, (ns - 1) * c.rail_per_bay, g2, p.rail.z, p.rigid_length, p.fix_rigid)
  local sx = {}
  for k = 1, ns do sx[k] = (k - 1) * p.spacing end
  local sleepers = add_sleepers(m, sx, p.ballast_top, ls2, g2, c.seat, c.mid)
  -- seed Ch. 3: "the spring elements beneath the middle sleeper are removed": in Recuero's
  -- model the unsupported sleeper keeps its pads (it hangs from the rails) and loses its
  -- vertical supports
  local npad = add_pads(m, rails, sleepers, p.pad, {})
  local skip = {}
  for _, k in ipairs(p.unsupported) do skip[k] = true end
  local nsup = 0
  for k, s in ipairs(sleepers) do
    if not skip[k] then
      nsup = nsup + sleeper_supports(m, s, g2, "z", kz, cz, su.at)
    end
    nsup = nsup + sleeper_supports(m, s, g2, "x", kx, cx, su.at)
    nsup = nsup + sleeper_supports(m, s, g2, "y", ky, cy, su.at)
  end
  if p.fix_sleeper_twist then fix_twist(m, sleepers, "ry") end
  store_sets(m, rails, sleepers)
  local layout = {
    kind = "recuero", model = m, params = p, length = L, spacing = p.spacing, sleeper_x = sx,
    rails = rails, sleepers = sleepers, gauge = p.gauge, rail_z = p.rail.z, top = p.ballast_top,
    pads = npad, supports = nsup, support_k = { x = kx, y = ky, z = kz }, cells = c,
    unsupported = p.unsupported,
  }
  layouts[m] = layout
  return m, layout
end

--- Build Recuero's model: rails and sleepers on discrete spring-dampers to ground.
function M.recuero(p)
  local m, lay = guarded(recuero_impl, p)
  return m, lay
end

-- ---- probes -------------------------------------------------------------------------------

M._layouts = layouts
function M._register(m, layout) layouts[m] = layout end

-- Probe implementations (P.*) raise parameter errors; the exported M.probe.* wrap them so
-- that the error points at the user's line.
local P = {}

local function layout_of(ml, fn)
  local lay = layouts[ml] or (type(ml) == "table" and ml.rails and ml) or nil
  if not lay then perr("%s: expected a model built by ballast.track / ballast.bridge or its layout", fn) end
  return lay
end

local function rail_of(lay, rail, fn)
  rail = rail or "right"
  local r = lay.rails[rail]
  if not r then perr("%s: rail must be \"right\" or \"left\", got %s", fn, tostring(rail)) end
  return r
end

local function ret(lay, i)
  local x, y, z = lay.model:node(i)
  return i, x, y, z
end

local function rail_node_at(lay, rail, x, fn)
  local r = rail_of(lay, rail, fn)
  local k = nearest_in(r.x, x)
  return ret(lay, r.nodes[k])
end

local function sleeper_index(lay, k, fn)
  if math.type(k) ~= "integer" or k < 1 or k > #lay.sleeper_x then
    perr("%s: sleeper %s out of range 1..%d", fn, tostring(k), #lay.sleeper_x)
  end
  return k
end

--- Rail node above sleeper k: node, x, y, z.
function P.rail_above_sleeper(ml, k, rail)
  local fn = "track.probe.rail_above_sleeper"
  local lay = layout_of(ml, fn)
  return rail_node_at(lay, rail, lay.sleeper_x[sleeper_index(lay, k, fn)], fn)
end

--- Rail node at the middle of span k (between sleepers k and k+1).
function P.rail_mid_span(ml, k, rail)
  local fn = "track.probe.rail_mid_span"
  local lay = layout_of(ml, fn)
  if math.type(k) ~= "integer" or k < 1 or k >= #lay.sleeper_x then
    perr("%s: span %s out of range 1..%d", fn, tostring(k), #lay.sleeper_x - 1)
  end
  return rail_node_at(lay, rail, 0.5 * (lay.sleeper_x[k] + lay.sleeper_x[k + 1]), fn)
end

--- Rail node nearest to x.
function P.rail_at(ml, x, rail)
  local fn = "track.probe.rail_at"
  local lay = layout_of(ml, fn)
  if type(x) ~= "number" then perr("%s: x must be a number", fn) end
  return rail_node_at(lay, rail, x, fn)
end

--- Sleeper k's node under the rail (the rail seat).
function P.sleeper_seat(ml, k, rail)
  local fn = "track.probe.sleeper_seat"
  local lay = layout_of(ml, fn)
  local s = lay.sleepers[sleeper_index(lay, k, fn)]
  local j = nearest_in(s.y, rail_of(lay, rail, fn).y)
  return ret(lay, s.nodes[j])
end

local function soil_node(lay, k, rail, z, part, fn)
  local r = rail_of(lay, rail, fn)
  local x = lay.sleeper_x[sleeper_index(lay, k, fn)]
  local sel = lay.model:select{ near = { x, r.y, z }, part = part }
  return ret(lay, sel[1])
end

--- Ballast node under sleeper k's rail seat at `depth` below the ballast top (default
--- half the ballast depth).
function P.ballast_under_sleeper(ml, k, rail, depth)
  local fn = "track.probe.ballast_under_sleeper"
  local lay = layout_of(ml, fn)
  if not lay.ballast_bottom then perr("%s: the model has no ballast", fn) end
  depth = depth or 0.5 * (lay.top - lay.ballast_bottom)
  return soil_node(lay, k, rail, lay.top - depth, "ballast", fn)
end

--- Subgrade node under sleeper k's rail seat at `depth` below the subgrade top (default 0).
function P.subgrade_under_sleeper(ml, k, rail, depth)
  local fn = "track.probe.subgrade_under_sleeper"
  local lay = layout_of(ml, fn)
  if not lay.subgrade_top then perr("%s: the model has no subgrade", fn) end
  return soil_node(lay, k, rail, lay.subgrade_top - (depth or 0), "subgrade", fn)
end

-- Bridge probes (layouts from bridge.approach carry abutment/slab/bridge stations).
local function bridge_of(ml, fn)
  local lay = layout_of(ml, fn)
  if not lay.abutment then perr("%s: the model has no bridge (build it with bridge.approach)", fn) end
  return lay
end

local function last_before(xs, x0)
  local best
  for k, v in ipairs(xs) do if v < x0 - 1e-9 then best = k end end
  return best
end
local function first_at_or_after(xs, x0)
  for k, v in ipairs(xs) do if v >= x0 - 1e-9 then return k end end
end

--- Rail node above the last sleeper before the (first) abutment.
function P.last_sleeper_before_abutment(ml, rail)
  local fn = "track.probe.last_sleeper_before_abutment"
  local lay = bridge_of(ml, fn)
  local k = last_before(lay.sleeper_x, lay.abutment[1])
  return P.rail_above_sleeper(lay, k, rail)
end

--- Rail node above the first sleeper on the abutment.
function P.first_sleeper_on_abutment(ml, rail)
  local fn = "track.probe.first_sleeper_on_abutment"
  local lay = bridge_of(ml, fn)
  local k = first_at_or_after(lay.sleeper_x, lay.abutment[1])
  return P.rail_above_sleeper(lay, k, rail)
end

--- Last rail node before the abutment.
function P.last_rail_node_before_abutment(ml, rail)
  local fn = "track.probe.last_rail_node_before_abutment"
  local lay = bridge_of(ml, fn)
  local r = rail_of(lay, rail, fn)
  return ret(lay, r.nodes[last_before(r.x, lay.abutment[1])])
end

--- First rail node on the abutment.
function P.first_rail_node_on_abutment(ml, rail)
  local fn = "track.probe.first_rail_node_on_abutment"
  local lay = bridge_of(ml, fn)
  local r = rail_of(lay, rail, fn)
  return ret(lay, r.nodes[first_at_or_after(r.x, lay.abutment[1])])
end

--- Rail node above the middle of the slab (or of where it would be without a slab).
function P.mid_slab(ml, rail)
  local fn = "track.probe.mid_slab"
  local lay = bridge_of(ml, fn)
  return rail_node_at(lay, rail, 0.5 * (lay.slab_x[1] + lay.slab_x[2]), fn)
end

--- Rail node above the first sleeper over the slab.
function P.slab_start(ml, rail)
  local fn = "track.probe.slab_start"
  local lay = bridge_of(ml, fn)
  local k = first_at_or_after(lay.sleeper_x, lay.slab_x[1])
  return P.rail_above_sleeper(lay, k, rail)
end

--- Rail node above the middle of the bridge span.
function P.mid_bridge(ml, rail)
  local fn = "track.probe.mid_bridge"
  local lay = bridge_of(ml, fn)
  return rail_node_at(lay, rail, 0.5 * (lay.bridge_x[1] + lay.bridge_x[2]), fn)
end

--- Rail node above the sleeper halfway between the model start and the slab start.
function P.away_from_slab(ml, rail)
  local fn = "track.probe.away_from_slab"
  local lay = bridge_of(ml, fn)
  return rail_node_at(lay, rail, 0.5 * lay.slab_x[1], fn)
end

--- All probes that apply to the model: {name = {node=, x=, y=, z=}, ...}.
function P.list(ml, rail)
  local lay = layout_of(ml, "track.probe.list")
  local out = {}
  local function put(name, i, x, y, z) out[name] = { node = i, x = x, y = y, z = z } end
  local ns = #lay.sleeper_x
  local mid = (ns + 1) // 2
  put("rail_above_sleeper_" .. mid, P.rail_above_sleeper(lay, mid, rail))
  if ns > 1 then put("rail_mid_span_" .. math.max(1, mid - 1), P.rail_mid_span(lay, math.max(1, mid - 1), rail)) end
  if lay.ballast_bottom then
    put("ballast_under_sleeper_" .. mid, P.ballast_under_sleeper(lay, mid, rail))
    put("subgrade_under_sleeper_" .. mid, P.subgrade_under_sleeper(lay, mid, rail))
  end
  if lay.abutment then
    for _, name in ipairs{ "away_from_slab", "slab_start", "mid_slab", "last_sleeper_before_abutment",
                           "last_rail_node_before_abutment", "first_rail_node_on_abutment",
                           "first_sleeper_on_abutment", "mid_bridge" } do
      put(name, P[name](lay, rail))
    end
  end
  return out
end


-- Exported probes: the raw ones behind the error guard (not tail calls: error levels).
local function guard_n(f)
  return function(...)
    local args = table.pack(...)
    local r = table.pack(guarded(function() return f(table.unpack(args, 1, args.n)) end))
    return table.unpack(r, 1, r.n)
  end
end
for name, f in pairs(P) do M.probe[name] = guard_n(f) end

return M
