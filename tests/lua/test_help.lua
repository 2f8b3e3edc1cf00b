-- test_help.lua: ballast.help prints the API reference from the shipped docs (issue 13).
-- Checks, against the docs/api/*.md files read here independently: every documented
-- function of the ballast table, of the library modules and of the classes prints its own
-- section (heading to the next heading) when passed as a value, i.e. the name lookup finds
-- the documented name; names given as strings ("Model:block", "Model.block", "render")
-- resolve; an object prints its class page and methods; BALLAST_DOCS moves the docs
-- (a private page is found); unknown names say so; ballast.track/bridge need no require.
local ballast = require "ballast"
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local src, bin = os.getenv("BALLAST_SOURCE"), os.getenv("BALLAST_BIN")
local help = ballast.help

-- sections of the docs, parsed here: "### name" to the next heading
local sections = {}
local p = io.popen("ls " .. src .. "/docs/api/*.md")
for path in p:lines() do
  local cur
  for line in io.lines(path) do
    local h = line:match("^###%s+`?([%w_%.:]+)")
    if h then cur = { line }; sections[h] = sections[h] or cur
    elseif line:match("^#") then cur = nil
    elseif cur then cur[#cur + 1] = line end
  end
end
p:close()
local function section(name)
  return sections[name] and (table.concat(sections[name], "\n"):gsub("%s+$", ""))
end

T.check(ballast.docs_dir and io.open(ballast.docs_dir .. "/api/render.md") ~= nil,
        "ballast.docs_dir has the API pages: " .. tostring(ballast.docs_dir))

-- every documented function value prints its own section
local checked = 0
local function try(name, f)
  if type(f) == "function" and section(name) then
    T.eq(help._text(f), section(name), "help(" .. name .. ")")
    checked = checked + 1
  end
end
for k, v in pairs(ballast) do try("ballast." .. k, v) end
for k, v in pairs(ballast.contact) do try("ballast.contact." .. k, v) end
for k, v in pairs(ballast.track) do try("track." .. k, v) end
for k, v in pairs(ballast.track.probe) do try("track.probe." .. k, v) end
for k, v in pairs(ballast.bridge) do try("bridge." .. k, v) end
local m = ballast.model()
for _, meth in ipairs{ "block", "beam", "spring", "select", "fix", "load", "solve_static", "modal" } do
  try("Model:" .. meth, m[meth])
end
T.check(checked > 40, checked .. " functions found their sections")

-- names as strings, objects, modules
T.eq(help._text("Model:block"), section("Model:block"), "method by name")
T.eq(help._text("Model.block"), section("Model:block"), "method with a dot")
T.eq(help._text("render"), section("ballast.render"), "short name")
local cls = help._text(m)
T.check(cls:match("The FE model") and cls:match("Model:block") and cls:match("Model:solve_static"),
        "an object prints its class page and methods")
local mod = help._text(ballast.track)
T.check(mod:match("track%.ballasted") and mod:match("track%.probe%.rail_at"), "a module lists its functions")
T.check(help._text():match("render%.md"), "help() lists the pages")
local t, why = help._text("no_such_name")
T.check(t == nil and why:match("no API documentation for 'no_such_name'"), "unknown name: " .. tostring(why))
T.check(select(2, help._text(print)):match("not part of the ballast API"), "a foreign function")
T.eq(help._name(ballast.import), "ballast.import", "function name of ballast.import")
T.eq(help._name(m.block), "Model:block", "function name of a method")

-- the runner prints it; BALLAST_DOCS points elsewhere
local dir = T.tmp("help_docs")
os.execute("mkdir -p '" .. dir .. "/api'")
local f = io.open(dir .. "/api/extra.md", "w")
f:write("# Extra\n\n### ballast.render\nprivate text for the test\n")
f:close()
local function run(env, chunk)
  local h = io.popen(env .. " '" .. bin .. "' -q -e '" .. chunk .. "' 2>&1")
  local out = h:read("a")
  h:close()
  return out
end
local out = run("", "ballast.help(ballast.render)")
T.check(out:find(section("ballast.render"), 1, true) == 1, "runner: ballast.help prints the section")
out = run("BALLAST_DOCS='" .. dir .. "'", "ballast.help(ballast.render)")
T.check(out:match("^### ballast.render\nprivate text for the test"), "BALLAST_DOCS moves the docs: " .. out)
out = run("", "print(ballast.bridge.approach ~= nil, type(ballast.track.ballasted))")
T.eq(out, "true\tfunction\n", "library modules without require in the runner")
T.done()
