-- test_modes_superpose.lua: Modes:displacements(q) = Phi q (modal superposition).
-- Independent checks: (1) against the same sum taken node by node through Modes:shape;
-- (2) physics: a cantilever under a tip load, q_k = phi_k . f / lambda_k (static modal
-- solution, Chopra eq. 12.6) with a static correction at the loaded DOF reproduces the
-- static FE solve (which for this Timoshenko beam equals P L^3/(3EI) + P L/(kGA) exactly).
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"

local L, E, nu, rho, P = 2.0, 210e9, 0.3, 7850, -1e3
local m = ballast.model()
m:material{ name = "steel", E = E, nu = nu, rho = rho }
m:section{ name = "r", rectangle = { 0.05, 0.1 } }
local nodes = m:beam{ from = {0, 0, 0}, to = {L, 0, 0}, n = 20, section = "r", material = "steel" }
m:fix{ nodes = m:select{ near = {0, 0, 0} } }
local tip = m:select{ near = {L, 0, 0} }[1]
local modes = m:modal{ count = 4, enrich = { nodes = { tip }, dofs = { "uz" } }, check = false }
local n = #modes.frequencies + modes.nenrich
T.eq(n, 5, "4 modes + 1 static correction")

-- static modal coordinates under P at the tip (uz)
local q = {}
for k = 1, n do
  local _, _, phz = modes:shape(k, tip)
  local lam = (2 * math.pi * (modes.frequencies[k] or modes.enrich_frequencies[k - #modes.frequencies])) ^ 2
  q[k] = phz * P / lam
end
local u = modes:displacements(q)
T.eq(#u, 3 * m.nnodes, "3 values per node")
-- (1) node-by-node superposition through Modes:shape
for _, nd in ipairs{ nodes[5], nodes[11], tip } do
  local s = 0
  for k = 1, n do local _, _, z = modes:shape(k, nd); s = s + z * q[k] end
  T.near(u[3 * nd], s, 1e-12, "Phi q at node " .. nd)
end
-- (2) the static solve
m:load{ nodes = { tip }, force = { 0, 0, P } }
local r = m:solve_static{}
for _, nd in ipairs{ nodes[8], tip } do
  local _, _, uz = r:u(nd)
  T.near(u[3 * nd], uz, 1e-8, "modal statics = FE statics at node " .. nd)
end
T.raises(function() modes:displacements({ 1, 2 }) end, "q has 2 entries, the basis has 5 columns", "wrong length")
T.raises(function() modes:displacements({ 1, 2, 0 / 0, 4, 5 }) end, "q%[3%] must be a finite number", "NaN")
T.done()
