-- ballast.help: the API reference at the prompt.
--
--   help(ballast.import)      help "Model:block"      help(model)      help(ballast.track)
--
-- `help(x)` (a global in the REPL; `ballast.help(x)` everywhere) prints the section of the
-- API reference (docs/api/*.md, shipped with ballast: ballast.docs_dir) that documents x:
--   * a function: found by its ballast name (ballast.render, Model:block, track.ballasted,
--     ballast.contact.hertz), which is looked up by scanning the ballast table, the
--     library modules (scripts/*.lua) and the methods of every ballast class;
--   * a string: the name itself ("ballast.render", "Model:block", "Model.block", "render",
--     "track.ballasted");
--   * a ballast object (a Model, Modes, ...) or a class name ("Model"): the introduction of
--     its page and the list of its methods;
--   * a library module (ballast.track): its page's introduction and its functions;
--   * nothing: how to use help and the list of pages.
-- Sections are the text from a "### name" heading to the next heading.  help._name(f)
-- gives a function's ballast name (the REPL prints functions as "function: ballast.import").
local M = {}

local docs        -- name -> section text; also pages, titles
local names       -- function value -> ballast name
local classes     -- class name -> true

local function ballast_table()
  local ok, b = pcall(require, "ballast")
  return ok and type(b) == "table" and b or _G.ballast
end

local function docs_dir()
  local b = ballast_table()
  return (b and b.docs_dir or "docs") .. "/api"
end

local function list_pages(dir)
  local pages = {}
  local p = io.popen('ls "' .. dir .. '"/*.md 2>/dev/null')
  if p then
    for path in p:lines() do pages[#pages + 1] = path end
    p:close()
  end
  table.sort(pages)
  return pages
end

-- Parse every page: sections by "### name" heading, page titles and introductions.
local function load_docs()
  if docs then return docs end
  docs = { sections = {}, order = {}, pages = {} }
  for _, path in ipairs(list_pages(docs_dir())) do
    local page = { path = path, file = path:match("([^/]+)$"), intro = {}, names = {} }
    docs.pages[#docs.pages + 1] = page
    local cur, in_intro = nil, true
    for line in io.lines(path) do
      local h = line:match("^###%s+`?([%w_%.:]+)")
      if h then
        cur = { name = h, lines = { line } }
        docs.sections[h] = docs.sections[h] or cur
        docs.order[#docs.order + 1] = h
        page.names[#page.names + 1] = h
        in_intro = false
      elseif line:match("^##?%s") then
        if line:match("^#%s") then page.title = line:gsub("^#%s+", "") end
        cur = nil
        if line:match("^##%s") then in_intro = false end
      elseif cur then
        cur.lines[#cur.lines + 1] = line
      end
      if in_intro and not h and not line:match("^#") then page.intro[#page.intro + 1] = line end
    end
  end
  return docs
end

-- ---- names of functions ---------------------------------------------------------------

-- A function may be reachable under several names (bridge.probe is track.probe): keep the
-- first name that has a section in the docs, else the alphabetically first, so the answer
-- does not depend on the iteration order of pairs().
local function add_name(f, name)
  local old = names[f]
  if old == nil then names[f] = name; return end
  local d = load_docs().sections
  if (d[name] ~= nil) ~= (d[old] ~= nil) then
    if d[name] then names[f] = name end
  elseif name < old then
    names[f] = name
  end
end

local function scan(tbl, prefix, seen)
  for k, v in pairs(tbl) do
    if type(k) == "string" and not k:match("^_") then
      if type(v) == "function" then
        add_name(v, prefix .. k)
      elseif type(v) == "table" and not seen[v] then
        seen[v] = true
        scan(v, prefix .. k .. ".", seen)
        seen[v] = nil   -- the same table under another name is scanned there too
      end
    end
  end
end

local function build_names()
  names, classes = {}, {}
  local b = ballast_table()
  if type(b) ~= "table" then return end
  scan(b, "ballast.", { [b] = true })
  for name, mt in pairs(debug.getregistry()) do
    if type(name) == "string" and type(mt) == "table" then
      local class = name:match("^ballast%.(%u[%w_]*)$")
      if class then
        classes[class] = true
        for _, field in ipairs{ "__index", "__methods" } do
          local methods = rawget(mt, field)
          if type(methods) == "table" then
            for k, v in pairs(methods) do
              if type(k) == "string" and type(v) == "function" and not k:match("^_") then
                add_name(v, class .. ":" .. k)
              end
            end
          end
        end
      end
    end
  end
  -- library modules: documented as "<module>.<fn>" (track.ballasted)
  local mt = getmetatable(b)
  local lazy = mt and rawget(mt, "__lazy")
  for mod in pairs(type(lazy) == "table" and lazy or {}) do
    local ok, m = pcall(require, "ballast." .. mod)
    if ok and type(m) == "table" then
      scan(m, mod .. ".", { [m] = true, [b] = true })
    elseif ok and type(m) == "function" then
      add_name(m, "ballast." .. mod)
    end
  end
end

--- The ballast name of a function ("ballast.import", "Model:block"), or nil.
function M._name(f)
  if type(f) ~= "function" then return nil end
  if not names or names[f] == nil then build_names() end
  return names[f]
end

-- ---- finding a section ----------------------------------------------------------------

local function class_of(v)
  local mt = getmetatable(v)
  local n = type(mt) == "table" and rawget(mt, "__name")
  return type(n) == "string" and n:match("^ballast%.(%u[%w_]*)$") or nil
end

local function module_of(v)
  local b = ballast_table()
  local mt = b and getmetatable(b)
  local lazy = mt and rawget(mt, "__lazy")
  for mod in pairs(type(lazy) == "table" and lazy or {}) do
    if package.loaded["ballast." .. mod] == v then return mod end
  end
  return nil
end

local function section_text(name)
  local s = load_docs().sections[name]
  return s and table.concat(s.lines, "\n"):gsub("%s+$", "") or nil
end

-- The page whose title names `ballast.<what>` (a class or a module).
local function page_of(what)
  for _, page in ipairs(load_docs().pages) do
    if page.title and page.title:find("ballast." .. what, 1, true) then return page end
  end
  return nil
end

local function group_text(what, prefix)
  local d = load_docs()
  local out = {}
  local page = page_of(what)
  if page then
    out[#out + 1] = "# " .. page.title .. "  (docs/api/" .. page.file .. ")"
    local intro = table.concat(page.intro, "\n"):gsub("^%s+", ""):gsub("%s+$", "")
    if intro ~= "" then out[#out + 1] = intro end
  end
  local list = {}
  for _, n in ipairs(d.order) do
    if n:sub(1, #prefix) == prefix then list[#list + 1] = n end
  end
  if #list == 0 and not page then return nil end
  if #list > 0 then
    out[#out + 1] = "Documented: " .. table.concat(list, ", ")
    out[#out + 1] = 'help "' .. list[1] .. '" prints one of them.'
  end
  return table.concat(out, "\n\n")
end

local function overview()
  local d = load_docs()
  local out = { "help(x) prints the API reference of x: a function (help(ballast.render)), a " ..
                "method name (help \"Model:block\"), an object (help(model)) or a module " ..
                "(help(ballast.track)).  Pages in " .. docs_dir() .. ":" }
  for _, page in ipairs(d.pages) do
    out[#out + 1] = string.format("  %-12s %s", page.file, page.title or "")
  end
  if #d.pages == 0 then out[#out + 1] = "  (none found: set BALLAST_DOCS to the docs/ directory)" end
  return table.concat(out, "\n")
end

local function lookup_name(s)
  local cands = { s, (s:gsub("%.(%w+)$", ":%1")), "ballast." .. s }
  for _, c in ipairs(cands) do
    local t = section_text(c)
    if t then return t end
  end
  local cls = s:match("^ballast%.(%u[%w_]*)$") or s:match("^(%u[%w_]*)$")
  if cls then return group_text(cls, cls .. ":") end
  local mod = s:match("^ballast%.(%l[%w_]*)$") or s:match("^(%l[%w_]*)$")
  if mod then return group_text(mod, mod .. ".") end
  return nil
end

--- The help text of x (what help(x) prints), or nil and the reason.
function M._text(x)
  if x == nil then return overview() end
  if type(x) == "string" then
    local t = lookup_name(x)
    if t then return t end
    return nil, string.format("no API documentation for '%s' in %s (try help() for the pages)",
                              x, docs_dir())
  end
  if type(x) == "function" then
    local n = M._name(x)
    if not n then return nil, "this function is not part of the ballast API" end
    return section_text(n) or ("function: " .. n .. " (no section in " .. docs_dir() .. ")")
  end
  local cls = class_of(x)
  if cls then return group_text(cls, cls .. ":") or ("ballast." .. cls .. ": no page found") end
  local mod = module_of(x)
  if mod then return group_text(mod, mod .. ".") or ("ballast." .. mod .. ": no page found") end
  if x == ballast_table() then return group_text("", "ballast.") end
  return nil, "no API documentation for a " .. type(x) .. " value"
end

setmetatable(M, { __call = function(_, x)
  local t, why = M._text(x)
  print(t or why)
end })

return M
