-- bench/mpi_modal.lua -- one modal solve of a long hex8 block (a track-like bar: length
-- nx cells, cross-section ny x nz, base fixed), for bench/mpi_modal.sh.
--   [mpirun -n R] ballast bench/mpi_modal.lua NX NY NZ COUNT BACKEND OUT.txt
-- Writes OUT.txt (rank 0): ndof, wall time of the solve, the phases, the frequencies; every
-- rank prints its peak resident memory (VmHWM) on stderr.
local ballast = require "ballast"
local nx, ny, nz, count = tonumber(arg[1]), tonumber(arg[2]), tonumber(arg[3]), tonumber(arg[4])
local backend, out = arg[5], arg[6]
local m = ballast.model()
m:material{ name = "soil", E = 1.5e8, nu = 0.3, rho = 1900 }
local L, W, H = nx * 0.25, ny * 0.25, nz * 0.25
m:block{ box = { { 0, -W / 2, -H }, { L, W / 2, 0 } }, n = { nx, ny, nz }, material = "soil", part = "soil" }
m:fix{ nodes = m:select{ plane = { point = { 0, 0, -H }, normal = { 0, 0, 1 } } }, dof = "all" }
local t0 = ballast.clock()
local modes = m:modal{ count = count, backend = backend, check = false }
local t = ballast.clock() - t0
local function hwm()
  local f = io.open("/proc/self/status")
  local s = f and f:read("a") or ""
  if f then f:close() end
  return tonumber(s:match("VmHWM:%s*(%d+)")) or 0
end
io.stderr:write(string.format("MEM rank %d VmHWM %.0f MB\n", ballast.mpi.rank(), hwm() / 1024))
if ballast.mpi.rank() == 0 then
  local st = modes.stats
  local f = assert(io.open(out, "w"))
  f:write(string.format("ndof %d\nranks %d\nwall %.3f\nfactor %.3f\nsolve %.3f\nsturm %.3f\nrhs %d\nnnz_L %.0f\n",
    modes.ndof or 0, ballast.mpi.size(), t, st.factor or 0, st.solves or 0, st.sturm or 0, st.rhs or 0, st.nnz_L or 0))
  for i = 1, #modes.frequencies do f:write(string.format("f %.15g\n", modes.frequencies[i])) end
  f:close()
end
