-- ballast.study: a small sweep helper for the seed's studies (issue 16; docs/api/study.md).
--
--   local study = require "ballast.study"
--   local s = study.new{ name = "damping", out = OUTDIR }
--   s:run{ cases = { { name = "z0", zeta = 0 }, { name = "z3", zeta = 0.03 } },
--          prepare = function(c) return build_model(c), { count = 300 } end,  -- optional
--          run = function(c) ... return { rows = {...}, series = {...}, values = {...} } end }
--   s:write_summary()                        -- OUTDIR/summary.csv
--   s:plot{ series = "uz", out = OUTDIR .. "/uz.png", ... }   -- the cases overlaid
--   s:report{ title = ..., sections = {...} }                 -- OUTDIR/report.md
--
-- Modes are computed once per distinct model and modal options and kept in a cache of
-- .modes files keyed by the model's fingerprint and the options (s:modes), so a second run
-- of a study does not solve again; a changed model has another fingerprint, hence another
-- file.  Finished cases are stored in OUTDIR/cases/<name>.lua and skipped on the next run
-- (resumable).  With jobs > 1 the pending cases run in child processes of the same script
-- (ballast.executable, the script and its arguments, BALLAST_STUDY_CASE=<name>): the parent
-- first computes the modes of every pending case (prepare), serially, so the children only
-- load them, then keeps `jobs` children running; each child runs its one case, stores it
-- and exits.  Deterministic: the summary does not depend on the order the cases finished.
local ballast = require "ballast"

local M = {}
local Study = {}
Study.__index = Study

local function fail(fn, msg) error(fn .. ": " .. msg, 3) end

-- ---- serialization of case results (numbers to 17 digits: exact round trip) ----------------

local function ser(v, out, depth)
  local t = type(v)
  if t == "number" then
    if v ~= v then out[#out + 1] = "0/0"
    elseif v == math.huge then out[#out + 1] = "math.huge"
    elseif v == -math.huge then out[#out + 1] = "-math.huge"
    elseif math.type(v) == "integer" then out[#out + 1] = string.format("%d", v)
    else out[#out + 1] = string.format("%.17g", v) end
  elseif t == "string" then out[#out + 1] = string.format("%q", v)
  elseif t == "boolean" then out[#out + 1] = tostring(v)
  elseif t == "table" then
    if depth > 20 then error("ballast.study: result nested too deeply", 0) end
    out[#out + 1] = "{"
    local n = #v
    for i = 1, n do ser(v[i], out, depth + 1); out[#out + 1] = "," end
    local keys = {}
    for k in pairs(v) do
      if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
    end
    table.sort(keys, function(a, b) return tostring(a) < tostring(b) end)
    for _, k in ipairs(keys) do
      if type(k) == "string" and k:match("^[%a_][%w_]*$") then out[#out + 1] = k .. "="
      else out[#out + 1] = "["; ser(k, out, depth + 1); out[#out + 1] = "]=" end
      ser(v[k], out, depth + 1)
      out[#out + 1] = ","
    end
    out[#out + 1] = "}"
  elseif t == "nil" then out[#out + 1] = "nil"
  else error("ballast.study: cannot store a " .. t .. " in a case result", 0) end
end

local function write_atomic(path, text)
  local tmp = path .. ".tmp" .. (ballast.mpi.size() > 1 and ballast.mpi.rank() or "")
  local f, err = io.open(tmp, "w")
  if not f then error("ballast.study: cannot write '" .. path .. "': " .. tostring(err), 0) end
  f:write(text)
  f:close()
  local ok, e2 = os.rename(tmp, path)
  if not ok then error("ballast.study: cannot write '" .. path .. "': " .. tostring(e2), 0) end
end

local function exists(path)
  local f = io.open(path, "r")
  if f then f:close() return true end
  return false
end

local function shell_quote(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

-- FNV-1a 32 of a string (the options part of a cache key)
local function fnv(s)
  local h = 2166136261
  for i = 1, #s do h = ((h ~ s:byte(i)) * 16777619) & 0xffffffff end
  return string.format("%08x", h)
end

-- ---- the study object -----------------------------------------------------------------------

local NEW_KEYS = { "name", "out", "jobs", "cache", "resume", "quiet", "params" }

local function ncores()
  local p = io.popen("nproc 2>/dev/null")
  local n = p and tonumber(p:read("l") or "")
  if p then p:close() end
  return n or 1
end

--- study.new{ name =, out =, jobs =, cache =, resume = true, quiet = false } -> Study
function M.new(p)
  local fn = "ballast.study.new"
  if type(p) ~= "table" then fail(fn, "expected a parameter table { name =, out = }") end
  ballast.checkopts(p, NEW_KEYS, fn, 3)
  if type(p.out) ~= "string" or p.out == "" then fail(fn, "'out' must be the output folder") end
  local s = setmetatable({}, Study)
  s.name = p.name or "study"
  s.out = p.out
  s.jobs = p.jobs or tonumber(os.getenv("BALLAST_JOBS") or "") or ncores()
  if math.type(s.jobs) ~= "integer" and s.jobs ~= math.floor(s.jobs) or s.jobs < 1 then
    fail(fn, "jobs = " .. tostring(p.jobs) .. " must be an integer >= 1")
  end
  s.jobs = math.floor(s.jobs)
  s.cache = p.cache or (s.out .. "/modes")
  s.resume = p.resume ~= false
  s.quiet = p.quiet
  -- what every case depends on besides its own fields (resolution, mode counts, ...): a kept
  -- case is reused only when its case table and these parameters are the ones asked now
  s.params = p.params or {}
  s.child = os.getenv("BALLAST_STUDY_CASE")
  s.cases, s.results, s.order = {}, {}, {}
  s.stats = { modal_solves = 0, modes_loaded = 0, cases_run = 0, cases_resumed = 0,
              t_modes = 0, t_cases = 0 }
  os.execute("mkdir -p " .. shell_quote(s.out .. "/cases") .. " " .. shell_quote(s.cache))
  return s
end

local function say(s, ...) if not s.quiet then io.stderr:write(string.format(...), "\n") end end

--- s:modes(model, opts) -> Modes, cached (opts as Model:modal's; true second value on a hit)
function Study:modes(model, opts)
  opts = opts or {}
  local key = {}
  ser(opts, key, 0)
  local path = string.format("%s/%s-%s.modes", self.cache, model:fingerprint(), fnv(table.concat(key)))
  local ok, modes = pcall(ballast.load_modes, path, model)
  if ok then
    self.stats.modes_loaded = self.stats.modes_loaded + 1
    return modes, true, path
  end
  if exists(path) then say(self, "ballast.study: %s unusable (%s); solving again", path, tostring(modes)) end
  local t0 = ballast.clock()
  modes = model:modal(opts)
  self.stats.t_modes = self.stats.t_modes + (ballast.clock() - t0)
  self.stats.modal_solves = self.stats.modal_solves + 1
  modes:save(path)
  return modes, false, path
end

--- s:timed(kind, f, ...) -> f(...): adds the wall time to the current case's timing[kind]
function Study:timed(kind, f, ...)
  local t0 = ballast.clock()
  local r = table.pack(f(...))
  local tm = self.timing or {}
  tm[kind] = (tm[kind] or 0) + ballast.clock() - t0
  self.timing = tm
  return table.unpack(r, 1, r.n)
end

local function case_path(s, name) return s.out .. "/cases/" .. name .. ".lua" end

local function key_of(v)
  local out = {}
  ser(v, out, 0)
  return table.concat(out)
end

-- a kept case, when its file is complete and was made for the same case and parameters
local function load_case(s, name, case)
  local f = loadfile(case_path(s, name), "t", {})
  if not f then return nil end
  local ok, r = pcall(f)
  if not (ok and type(r) == "table" and r.done) then return nil end
  if case and (key_of(r.case) ~= key_of(case) or key_of(r.params or {}) ~= key_of(s.params)) then
    say(s, "ballast.study %s: case '%s' was kept for other parameters; running it again", s.name, name)
    return nil
  end
  return r
end

local function run_one(s, c, run)
  s.timing = {}
  local t0 = ballast.clock()
  local r = run(c, s)
  if type(r) ~= "table" then
    error(string.format("ballast.study: case '%s': run must return a table { rows =, series =, values = }", c.name), 0)
  end
  r.timing = s.timing
  r.timing.total = ballast.clock() - t0
  r.case = c
  r.params = s.params
  r.done = true
  local out = { "return " }
  ser(r, out, 0)
  write_atomic(case_path(s, c.name), table.concat(out) .. "\n")
  return r
end

-- Under mpirun (docs/mpi.md): every rank runs the script; the pending cases are dealt round
-- robin (case i to rank (i-1) % size, so the split does not depend on timing), each rank runs
-- and stores its own, then every rank's results go to every rank (ballast.mpi.allgather of
-- the exact serialization), so the summary, plots and report are the serial sweep's.  A case
-- that fails on one rank is reported by all of them after the exchange (no rank is left
-- waiting).
-- the cases i of list with (i-1) % n == k: share k of n, independent of timing
local function deal(list, k, n)
  local part = {}
  for i, c in ipairs(list) do
    if (i - 1) % n == k then part[#part + 1] = c end
  end
  return part
end

local function run_ranks(self, pending, run)
  local rank, size = ballast.mpi.rank(), ballast.mpi.size()
  local mine = deal(pending, rank, size)
  local results = {}
  local ok, err = pcall(function()
    for i, c in ipairs(mine) do
      say(self, "ballast.study %s: rank %d/%d case %d/%d '%s'", self.name, rank, size, i, #mine, c.name)
      results[c.name] = run_one(self, c, run)
      results[c.name].rank = rank
    end
  end)
  local out = { "return " }
  ser({ ok = ok, err = (not ok) and tostring(err) or nil, results = results }, out, 0)
  local all = ballast.mpi.allgather(table.concat(out))
  for r, text in ipairs(all) do
    local f = load(text, "=rank " .. (r - 1), "t", {})
    local t = f and f()
    if type(t) ~= "table" then error("ballast.study: rank " .. (r - 1) .. " sent no results", 0) end
    if not t.ok then error(string.format("ballast.study: a case on rank %d failed: %s", r - 1, t.err), 0) end
    for name, res in pairs(t.results) do
      self.results[name] = res
      self.stats.cases_run = self.stats.cases_run + 1
    end
  end
  self.ranks = size
end

--- s:run{ cases = {...}, run = function(case, s) -> result, prepare = function(case) -> model, opts }
function Study:run(p)
  local fn = "Study:run"
  ballast.checkopts(p, { "cases", "run", "prepare" }, fn, 3)
  if type(p.cases) ~= "table" or #p.cases == 0 then fail(fn, "'cases' must be a non-empty list of case tables") end
  if type(p.run) ~= "function" then fail(fn, "'run' must be a function(case, study)") end
  local seen = {}
  for i, c in ipairs(p.cases) do
    if type(c) ~= "table" or type(c.name) ~= "string" or not c.name:match("^[%w_%-%.]+$") then
      fail(fn, string.format("cases[%d] needs a name of letters, digits, '_', '-', '.'", i))
    end
    if seen[c.name] then fail(fn, "two cases named '" .. c.name .. "'") end
    seen[c.name] = true
  end
  -- a child process: run its case only, store it, exit
  if self.child then
    for _, c in ipairs(p.cases) do
      if c.name == self.child then
        run_one(self, c, p.run)
        os.exit(0)
      end
    end
    error("ballast.study: child case '" .. self.child .. "' is not among the cases", 0)
  end
  local pending = {}
  for _, c in ipairs(p.cases) do
    self.cases[#self.cases + 1] = c
    self.order[#self.order + 1] = c.name
    local r = self.resume and load_case(self, c.name, c) or nil
    if r then
      self.results[c.name] = r
      self.stats.cases_resumed = self.stats.cases_resumed + 1
    else
      pending[#pending + 1] = c
    end
  end
  if #pending > 0 and self.resume and self.stats.cases_resumed > 0 then
    say(self, "ballast.study %s: %d case(s) kept from an earlier run, %d to run", self.name,
        self.stats.cases_resumed, #pending)
  end
  -- a task of a scheduler's job array (docs/mpi.md): BALLAST_STUDY_SHARD=k/n runs pending
  -- case i when (i-1) % n == k, stores it and exits; a last run without it finds every case
  -- kept and writes the summary
  local shard = os.getenv("BALLAST_STUDY_SHARD")
  if shard and shard ~= "" then
    local k, n = shard:match("^(%d+)/(%d+)$")
    k, n = tonumber(k), tonumber(n)
    if not (k and n and n >= 1 and k < n) then
      error("ballast.study: BALLAST_STUDY_SHARD = '" .. shard .. "' must be k/n with 0 <= k < n", 0)
    end
    -- (a task started with mpirun deals its share over its ranks too)
    local part = deal(deal(pending, k, n), ballast.mpi.rank(), ballast.mpi.size())
    for i, c in ipairs(part) do
      say(self, "ballast.study %s: shard %d/%d case %d/%d '%s'", self.name, k, n, i, #part, c.name)
      run_one(self, c, p.run)
    end
    ballast.mpi.barrier()
    os.exit(0)
  end
  local t0 = ballast.clock()
  if ballast.mpi.size() > 1 then
    run_ranks(self, pending, p.run)
  elseif #pending <= 1 or self.jobs <= 1 then
    for i, c in ipairs(pending) do
      say(self, "ballast.study %s: case %d/%d '%s'", self.name, i, #pending, c.name)
      self.results[c.name] = run_one(self, c, p.run)
      self.stats.cases_run = self.stats.cases_run + 1
    end
  else
    -- the modes of every pending case first (serially: a factorization uses every core)
    if p.prepare then
      for _, c in ipairs(pending) do
        local model, opts = p.prepare(c)
        if model then self:modes(model, opts) end
      end
      collectgarbage()
    end
    local script = arg and arg[0]
    if not script then error("ballast.study: parallel cases need the script's path (arg[0])", 0) end
    local args = {}
    for i = 1, #arg do args[#args + 1] = shell_quote(arg[i]) end
    local running, nexti = {}, 1
    local function start(c)
      local done = self.out .. "/cases/" .. c.name .. ".exit"
      os.remove(done)
      local cmd = string.format("(BALLAST_STUDY_CASE=%s BALLAST_QUIET=1 OPENBLAS_NUM_THREADS=1 %s -q %s %s > %s 2>&1; echo $? > %s) &",
        shell_quote(c.name), shell_quote(ballast.executable), shell_quote(script), table.concat(args, " "),
        shell_quote(self.out .. "/cases/" .. c.name .. ".log"), shell_quote(done))
      os.execute(cmd)
      running[c.name] = { case = c, done = done }
      say(self, "ballast.study %s: started case '%s' (%d jobs)", self.name, c.name, self.jobs)
    end
    local nrun = 0
    while nexti <= #pending or nrun > 0 do
      while nrun < self.jobs and nexti <= #pending do
        start(pending[nexti]); nexti = nexti + 1; nrun = nrun + 1
      end
      os.execute("sleep 0.2")
      for name, job in pairs(running) do
        local f = io.open(job.done)
        local code = f and tonumber(f:read("l") or "")
        if f then f:close() end
        if code then
          running[name] = nil
          nrun = nrun - 1
          os.remove(job.done)
          local r = load_case(self, name, job.case)
          if code ~= 0 or not r then
            local lf = io.open(self.out .. "/cases/" .. name .. ".log")
            local log = lf and lf:read("a") or ""
            if lf then lf:close() end
            error(string.format("ballast.study: case '%s' failed (exit %s):\n%s", name, tostring(code),
                                log:sub(-2000)), 0)
          end
          self.results[name] = r
          self.stats.cases_run = self.stats.cases_run + 1
          say(self, "ballast.study %s: case '%s' done in %.1f s", self.name, name, r.timing.total or 0)
        end
      end
    end
  end
  self.stats.t_cases = self.stats.t_cases + (ballast.clock() - t0)
  return self.results
end

-- ---- summary, plots, report ------------------------------------------------------------------

M.COLUMNS = { "case", "slab", "speed_m_s", "modes", "damping", "probe", "peak_uz_m", "peak_N_N",
              "min_N_N", "peak_dszz_Pa" }

--- s:summary() -> rows (every case's rows, in case order)
function Study:summary()
  local rows = {}
  for _, name in ipairs(self.order) do
    local r = self.results[name]
    for _, row in ipairs(r and r.rows or {}) do
      local t = {}
      for k, v in pairs(row) do t[k] = v end
      t.case = t.case or name
      rows[#rows + 1] = t
    end
  end
  return rows
end

local function csv_field(v)
  if v == nil then return "" end
  if type(v) == "number" then
    if math.type(v) == "integer" then return string.format("%d", v) end
    return string.format("%.10g", v)
  end
  local s = tostring(v)
  if s:find('[,"\n]') then s = '"' .. s:gsub('"', '""') .. '"' end
  return s
end

--- s:write_summary([path [, columns]]) -> path (default OUTDIR/summary.csv, study.COLUMNS)
function Study:write_summary(path, columns)
  path = path or (self.out .. "/summary.csv")
  columns = columns or M.COLUMNS
  local lines = { table.concat(columns, ",") }
  for _, row in ipairs(self:summary()) do
    local f = {}
    for i, c in ipairs(columns) do f[i] = csv_field(row[c]) end
    lines[#lines + 1] = table.concat(f, ",")
  end
  if ballast.mpi.rank() == 0 then write_atomic(path, table.concat(lines, "\n") .. "\n") end
  return path
end

--- s:plot{ series = name, cases = {names} (all), label = function(case) | field, out =, ... }
-- overlays result.series[name] = { x = {...}, y = {...} } of the cases (ballast.plot keys pass)
function Study:plot(p)
  local fn = "Study:plot"
  if type(p) ~= "table" or type(p.series) ~= "string" then fail(fn, "give series = the name of a case series") end
  local names = p.cases or self.order
  local series = {}
  for _, name in ipairs(names) do
    local r = self.results[name]
    if not r then fail(fn, "no case '" .. tostring(name) .. "'") end
    local sr = r.series and r.series[p.series]
    if not sr then fail(fn, "case '" .. name .. "' has no series '" .. p.series .. "'") end
    local label = name
    if type(p.label) == "function" then label = p.label(r.case, r)
    elseif type(p.label) == "string" then label = tostring(r.case[p.label]) end
    local y = sr.y
    if p.scale then
      y = {}
      for i, v in ipairs(sr.y) do y[i] = v * p.scale end
    end
    series[#series + 1] = { x = sr.x, y = y, label = label, dashed = sr.dashed }
  end
  for _, extra in ipairs(p.extra or {}) do series[#series + 1] = extra end
  local q = { series = series }
  for k, v in pairs(p) do
    if k ~= "series" and k ~= "cases" and k ~= "label" and k ~= "scale" and k ~= "extra" then q[k] = v end
  end
  return ballast.plot(q)
end

--- s:report{ title =, intro =, sections = { { heading =, text =, table = { header = {...}, rows = {...} }, images = {...} } } }
function Study:report(p)
  local L = { "# " .. (p.title or self.name), "" }
  if p.intro then L[#L + 1] = p.intro; L[#L + 1] = "" end
  for _, sec in ipairs(p.sections or {}) do
    L[#L + 1] = "## " .. sec.heading
    L[#L + 1] = ""
    if sec.text then L[#L + 1] = sec.text; L[#L + 1] = "" end
    if sec.table then
      L[#L + 1] = "| " .. table.concat(sec.table.header, " | ") .. " |"
      local sep = {}
      for i = 1, #sec.table.header do sep[i] = "---" end
      L[#L + 1] = "|" .. table.concat(sep, "|") .. "|"
      for _, row in ipairs(sec.table.rows) do
        local c = {}
        for i, v in ipairs(row) do c[i] = tostring(v) end
        L[#L + 1] = "| " .. table.concat(c, " | ") .. " |"
      end
      L[#L + 1] = ""
    end
    for _, img in ipairs(sec.images or {}) do
      L[#L + 1] = string.format("![%s](%s)", img, img)
      L[#L + 1] = ""
    end
  end
  local st = self.stats
  L[#L + 1] = "## Run"
  L[#L + 1] = ""
  L[#L + 1] = string.format("%d cases (%d run now, %d kept from an earlier run); %d modal solve(s) "
    .. "(%.1f s), %d basis(es) from the cache `%s`; cases %.1f s wall; %s.", #self.order,
    st.cases_run, st.cases_resumed, st.modal_solves, st.t_modes, st.modes_loaded, self.cache,
    st.t_cases, self.ranks and string.format("%d MPI ranks", self.ranks) or ("jobs " .. self.jobs))
  L[#L + 1] = ""
  local path = self.out .. "/report.md"
  if ballast.mpi.rank() == 0 then write_atomic(path, table.concat(L, "\n")) end
  return path
end

--- study.options(arg, defaults) -> outdir, opts: --resolution r, --speeds 15,30, --jobs n, --fresh
-- (outdir default: "<script name>-out", so two studies never resume each other's cases)
function M.options(argv, defaults)
  if argv ~= nil and type(argv) ~= "table" then
    error("study.options: argv must be the script's arg table (or nil), got " .. type(argv), 2)
  end
  if defaults ~= nil and type(defaults) ~= "table" then
    error("study.options: defaults must be a table (or nil), got " .. type(defaults), 2)
  end
  local o = {}
  for k, v in pairs(defaults or {}) do o[k] = v end
  local out
  local i = 1
  while argv and argv[i] do
    local a = argv[i]
    if type(a) ~= "string" then error("study.options: argv[" .. i .. "] must be a string, got " .. type(a), 2) end
    if a == "--resolution" then o.resolution = tonumber(argv[i + 1]); i = i + 2
    elseif a == "--speeds" then
      o.speeds = {}
      for v in tostring(argv[i + 1]):gmatch("[^,]+") do o.speeds[#o.speeds + 1] = tonumber(v) end
      i = i + 2
    elseif a == "--jobs" then o.jobs = tonumber(argv[i + 1]); i = i + 2
    elseif a == "--modes" then
      o.modes = {}
      for v in tostring(argv[i + 1]):gmatch("[^,]+") do o.modes[#o.modes + 1] = tonumber(v) end
      i = i + 2
    elseif a == "--fresh" then o.fresh = true; i = i + 1
    elseif a:sub(1, 2) == "--" then error("unknown option '" .. a .. "' (--resolution r, --speeds a,b, --modes a,b, --jobs n, --fresh)", 0)
    else out = a; i = i + 1 end
  end
  if o.resolution and not (o.resolution > 0) then error("--resolution must be > 0", 0) end
  for _, v in ipairs(o.speeds or {}) do if not (v and v > 0) then error("--speeds must be positive numbers", 0) end end
  if not out then
    local script = argv and argv[0] and argv[0]:match("([^/]+)%.lua$")
    out = (script or "study") .. "-out"
  end
  return out, o
end

return M
