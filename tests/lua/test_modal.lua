-- test_modal.lua: Model:modal{}, ballast.Modes, ballast.load_modes.
-- Physics: a pinned-pinned steel beam (60 Timoshenko elements) with a square section, whose
-- bending frequencies in the two planes coincide (every flexural mode doubled), against the
-- Timoshenko frequency equation for simply supported beams,
--   (kGA a^2 - rhoA w^2)(EI a^2 + kGA - rhoI w^2) = (kGA a)^2,  a = n pi / L
-- (Timoshenko 1921; Han, Benaroya & Wei, JSV 225, 1999).  Plus: file round trip, stale
-- fingerprint refused, damping options, enrichment, restriction, participation, bad input.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local tmp = os.getenv("BALLAST_TEST_TMP") or "."

local L, h, E, nu, rho = 4.0, 0.2, 210e9, 0.3, 7850
local function beam_model()
  local m = ballast.model()
  m:material{ name = "steel", E = E, nu = nu, rho = rho, alpha = 0.5, beta = 1e-5 }
  m:section{ name = "sq", rectangle = { h, h } }
  local nodes = m:beam{ from = {0, 0, 0}, to = {L, 0, 0}, n = 60, section = "sq", material = "steel" }
  local a = m:select{ near = {0, 0, 0} }
  local b = m:select{ near = {L, 0, 0} }
  m:fix{ nodes = a, dof = "ux,uy,uz,rx" }
  m:fix{ nodes = b, dof = "uy,uz,rx" }
  return m, nodes
end

local function timoshenko_ss(n)
  local G, A, I, k = E / (2 * (1 + nu)), h * h, h ^ 4 / 12, 5 / 6
  local a = n * math.pi / L
  local kGA, EI, rA, rI = k * G * A, E * I, rho * A, rho * I
  local c2 = rA * rI
  local c1 = -(rA * (EI * a * a + kGA) + rI * kGA * a * a)
  local c0 = kGA * a * a * (EI * a * a + kGA) - kGA * kGA * a * a
  local x = (-c1 - math.sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2)
  return math.sqrt(x) / (2 * math.pi)
end

local m, rail = beam_model()
local modes = m:modal{ count = 6, damping = 0.02 }
T.check(modes.count == 6, "6 modes")
do   -- modes.stats: every phase timed, counts consistent with the solve
  local s = modes.stats
  T.check(type(s) == "table", "modes.stats is a table")
  for _, k in ipairs{ "factor", "solves", "products", "orthogonalization", "rayleigh_ritz",
                      "residuals", "sturm", "total" } do
    T.check(type(s[k]) == "number" and s[k] >= 0 and s[k] <= s.total + 1e-9,
            "stats." .. k .. " in [0, total]")
  end
  T.check(s.factor > 0 and s.total > 0, "factor and total timed")
  T.check(s.solve == nil, "the block solves are stats.solves (issue 17's name), not stats.solve")
  T.check(s.sturm_factorizations == 1, "one inertia factorization for a count solve")
  T.check(s.threads >= 1 and s.nnz_L > 0, "threads and nnz_L")
  T.check(s.rhs == 0 or s.rhs >= modes.count, "rhs: none (dense path) or at least one per mode")
end
local f = modes.frequencies
for n = 1, 3 do
  local fe = timoshenko_ss(n)
  T.near(f[2 * n - 1], fe, 2e-4, "bending mode " .. n .. " (plane 1) vs Timoshenko")
  T.near(f[2 * n], fe, 2e-4, "bending mode " .. n .. " (plane 2) vs Timoshenko")
  T.near(f[2 * n], f[2 * n - 1], 1e-9, "repeated pair " .. n)
end
T.check(modes.max_residual <= 1e-8, "residuals <= 1e-8: " .. modes.max_residual)
T.check(modes.orth_error <= 1e-10, "Phi^T M Phi = I: " .. modes.orth_error)
T.check(modes.sturm_count == 6, "Sturm count 6")
T.near(modes.zeta[3], 0.02, 1e-15, "uniform damping")
print(modes)

-- shape at mid-span: one of the pair has |u| at mid-span, the shape is M-normalized
local mid = m:select{ near = {L / 2, 0, 0} }[1]
local ux, uy, uz = modes:shape(1, mid)
T.check(math.abs(uy) + math.abs(uz) > 0, "mode 1 moves mid-span")

-- save / load / fingerprint
local path = tmp .. "/test_modal.modes"
modes:save(path)
local back = ballast.load_modes(path, m)
T.near(back.frequencies[5], f[5], 0, "load round trip")
local m2 = beam_model()
m2:material{ name = "soft", E = 1e9, nu = 0.3, rho = 1000 }
m2:beam{ from = {L, 0, 0}, to = {L, 1, 0}, n = 2, section = "sq", material = "soft" }
T.raises(function() ballast.load_modes(path, m2) end, "fingerprint", "stale file refused")
T.raises(function() ballast.load_modes(tmp .. "/nonexistent.modes") end, "cannot open", "missing file")

-- damping options
local r = m:modal{ count = 4, damping = { alpha = 0.5, beta = 1e-5 } }
local w1 = 2 * math.pi * r.frequencies[1]
T.near(r.zeta[1], 0.5 / (2 * w1) + 1e-5 * w1 / 2, 1e-12, "Rayleigh zeta")
local rm = m:modal{ count = 4, damping = "rayleigh" }   -- materials' alpha/beta projected
T.near(rm.zeta[1], r.zeta[1], 1e-8, "projected material Rayleigh = formula")
local pm = m:modal{ count = 4, damping = { 0.01, 0.03 } }
T.near(pm.zeta[4], 0.03, 0, "per-mode zeta, last repeated")

-- enrichment with unit loads on the beam's vertical DOF
local en = m:modal{ count = 4, enrich = { nodes = rail, dofs = { "uz" } } }
T.check(en.nenrich > 0 and en.nenrich <= #rail:list(), "enrichment vectors: " .. en.nenrich)
T.check(en.orth_error < 1e-10, "enriched basis M-orthonormal")
T.check(en.enrich_frequencies[1] > en.frequencies[4], "enrichment above the modes")

-- restriction (nodal elimination) and participation
local half = m:select{ where = function(x) return x < L / 2 + 1e-9 end }
local sub = modes:restrict(half)
T.check(sub.ndof < modes.ndof and sub.count == 6, "restricted rows")
local sx, sy, sz = sub:shape(3, mid)
local fx, fy, fz = modes:shape(3, mid)
T.near(sz, fz, 0, "restricted shape equals the full one")
local gz, mz = modes:participation("z", m)
T.check(#mz == 6 and mz[1] + mz[2] > 0, "participation")

-- mode shapes to .vtu (ParaView): the file exists and names the fields
local vtu = tmp .. "/test_modal.vtu"
modes:write_vtu(vtu, m, { modes = {1, 2}, binary = false })
local txt = io.open(vtu):read("a")
T.check(txt:find("mode_1_") ~= nil and txt:find("mode_2_") ~= nil, "vtu has the mode fields")
T.raises(function() modes:write_vtu(vtu, m, { modes = {99} }) end, "out of range", "vtu bad mode")

-- bad input
T.raises(function() m:modal{ count = 0 } end, "count must be > 0", "count 0")
T.raises(function() m:modal{ count = 100000 } end, "exceeds the number of DOF", "count > DOF")
T.raises(function() m:modal{ cout = 3 } end, "unknown parameter 'cout'", "typo")
-- truncation: the lowest n eigenpairs of one solve equal those of a solve for n
local six = m:modal{ count = 6 }
local three = six:truncate(3)
local solve3 = m:modal{ count = 3 }
T.eq(#three, 3, "truncate(3): three eigenmodes")
T.eq(three.nenrich, 0, "truncate drops static corrections")
for j = 1, 3 do T.near(three.frequencies[j], solve3.frequencies[j], 1e-9, "truncated frequency " .. j .. " = a 3-mode solve") end
local a1 = select(3, three:shape(1, mid))
local b1 = select(3, solve3:shape(1, mid))
T.near(math.abs(a1), math.abs(b1), 1e-6, "truncated shape 1 = that of a 3-mode solve (up to sign)")
T.raises(function() six:truncate(7) end, "n = 7 out of range 1%.%.6", "truncate beyond the eigenmodes")
three:set_damping(0.05)
T.eq(three.zeta[3], 0.05, "set_damping(zeta): uniform")
three:set_damping{ 0.01, 0.02 }
T.eq(three.zeta[1], 0.01, "set_damping{...}: per mode")
T.eq(three.zeta[3], 0.02, "set_damping{...}: last value repeated")
T.raises(function() three:set_damping(-0.1) end, "zeta must be finite and >= 0", "negative damping")
T.eq(six.zeta[1], 0, "the truncated copy's damping does not touch the original")

-- a .modes header with two huge counts: their sum overflowed int64 in the size check
-- (undefined behaviour; found by tools/fuzz.sh) -- now refused as corrupt sizes
do
  local bad = tmp .. "/test_modal_huge.modes"
  local h = assert(io.open(bad, "wb"))
  h:write("BLMODES\0", string.pack("<I4I4i8i8i8", 1, 0, 24, 7296077817352487404, 8449091128765796270),
          string.rep("\0", 256))
  h:close()
  T.raises(function() ballast.load_modes(bad) end, "corrupt sizes", "huge mode counts in a .modes header")
end

local free = ballast.model()
free:material{ name = "steel", E = E, nu = nu, rho = rho }
free:section{ name = "sq", rectangle = { h, h } }
free:beam{ from = {0, 0, 0}, to = {L, 0, 0}, n = 20, section = "sq", material = "steel" }
T.raises(function() free:modal{ count = 3 } end, "negative shift", "unconstrained")
local rigid = free:modal{ count = 8, shift = -100 }
T.check(rigid.frequencies[6] < 1e-3 and rigid.frequencies[7] > 1, "6 rigid-body modes")
do   -- resource limit: the solve's memory is estimated before the factorization and refused
  -- beyond the budget, with the figures and the parameters to change; nothing is left behind
  ballast.options{ memory = 1e4 }
  local ok, err = pcall(m.modal, m, { count = 6 })
  ballast.options{ memory = false }
  T.check(not ok and err:find("the solve needs about", 1, true) and err:find("count", 1, true)
          and err:find("BALLAST_MEMORY", 1, true), "modal refused beyond the memory budget: " .. tostring(err))
  local again = m:modal{ count = 6 }
  T.near(again.frequencies[1], modes.frequencies[1], 1e-12, "same modes after the refusal")
end

do   -- an Euler-Bernoulli cantilever (k = 0) of 240 elements takes the Lanczos path (1440 DOF):
  -- its pairs pass the operator test but K's stiff axial directions keep the true residual
  -- above the locking bound; the solver must detect the stagnation, lock on the operator
  -- test and purify (it reported "only 0 of 9 modes converged after 200 restarts" before).
  -- Reference: cantilever f_n = (beta_n L)^2 / (2 pi L^2) sqrt(EI / (rho A)).
  local E, rho, b, h, Lc = 210e9, 7850, 0.05, 0.03, 2.0
  local eb = ballast.model()
  eb:material{ name = "steel", E = E, nu = 0.3, rho = rho }
  eb:section{ name = "s", rectangle = { b, h }, k = 0 }
  eb:beam{ from = {0, 0, 0}, to = {Lc, 0, 0}, n = 240, section = "s", material = "steel" }
  eb:fix{ nodes = eb:select{ near = {0, 0, 0} }, dof = "all" }
  local em = eb:modal{ count = 8, check = false }
  local function fc(bl, I) return bl ^ 2 / (2 * math.pi * Lc ^ 2) * math.sqrt(E * I / (rho * b * h)) end
  local Ithin, Iwide = b * h ^ 3 / 12, h * b ^ 3 / 12
  T.check(em.stats.rhs > 0, "Lanczos path (not dense)")
  T.near(em.frequencies[1], fc(1.875104, Ithin), 1e-3, "EB cantilever mode 1 (thin plane)")
  T.near(em.frequencies[2], fc(1.875104, Iwide), 1e-3, "EB cantilever mode 1 (wide plane)")
  T.near(em.frequencies[3], fc(4.694091, Ithin), 1e-3, "EB cantilever mode 2 (thin plane)")
  T.check(em.orth_error < 1e-12, "orthogonal after purification")
end

do   -- a band solve (range with fmin >= fmax / sqrt 2): the shift inside the range, its own
  -- LDL^T; the same modes as the shift below the spectrum (band = false), the Timoshenko
  -- bending frequencies 12..14 (each doubled) among them, and the count proves it.
  local bm = ballast.model()
  bm:material{ name = "steel", E = E, nu = nu, rho = rho }
  bm:section{ name = "sq", rectangle = { h, h } }
  bm:beam{ from = {0, 0, 0}, to = {L, 0, 0}, n = 400, section = "sq", material = "steel" }
  bm:fix{ nodes = bm:select{ near = {0, 0, 0} }, dof = "ux,uy,uz,rx" }
  bm:fix{ nodes = bm:select{ near = {L, 0, 0} }, dof = "uy,uz,rx" }
  bm:load{ nodes = bm:select{ near = {L / 3, 0, 0} }, force = {0, 0, -1e4} }   -- a truncation pattern
  local lo = 0.5 * (timoshenko_ss(11) + timoshenko_ss(12))
  local hi = 0.5 * (timoshenko_ss(14) + timoshenko_ss(15))
  local inb = bm:modal{ range = { lo, hi } }   -- check = true (default): no figure for a shifted solve
  local below = bm:modal{ range = { lo, hi }, band = false, check = false }
  T.check(inb.stats.band == 1 and below.stats.band == 0, "band path chosen (fmin >= fmax / sqrt 2), and refused")
  T.check(inb.count == below.count and inb.count >= 6, "same count: " .. inb.count .. " / " .. below.count)
  for j = 1, math.min(inb.count, below.count) do
    T.near(inb.frequencies[j], below.frequencies[j], 1e-9, "band mode " .. j .. " = shift-below mode")
  end
  for n = 12, 14 do
    local fe, best = timoshenko_ss(n), math.huge
    for j = 1, inb.count do best = math.min(best, math.abs(inb.frequencies[j] - fe) / fe) end
    T.check(best <= 1e-3, "Timoshenko bending mode " .. n .. " in the band (FE vs continuum): " .. best)
  end
  T.check(inb.max_residual <= 1e-8 and inb.orth_error <= 1e-10, "band quality figures")
  T.check(inb.truncation == nil, "no truncation figure from a band solve (sigma inside the band)")
  T.check(inb.stats.rhs < below.stats.rhs, "fewer right-hand sides: " .. inb.stats.rhs .. " < " .. below.stats.rhs)
  T.raises(function() bm:modal{ range = { lo, hi }, band = "yes" } end, "field 'band' must be true", "band not a boolean")
  ballast.options{ memory = 1e5 }   -- the budget holds for band solves too
  local ok, err = pcall(bm.modal, bm, { range = { lo, hi } })
  ballast.options{ memory = false }
  T.check(not ok and tostring(err):find("the solve needs about", 1, true), "band solve refused beyond the memory budget: " .. tostring(err))
  T.raises(function() bm:modal{ count = 5, band = true } end, "field 'band' needs range", "band with count")
end

T.done()
