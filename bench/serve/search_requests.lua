-- wrk script of the serve load test (bench/serve.sh): POST /api/search with
-- the search benchmark's drawings (one JSON object a line in the file named
-- by SKETCHES), a page of 12 results as the page asks for; each wrk thread
-- starts at another drawing. Prints how many answers were not 2xx/3xx.
local bodies = {}
for line in io.lines(os.getenv("SKETCHES")) do
  if #line > 0 then bodies[#bodies + 1] = '{"sketch": ' .. line .. ', "count": 12}' end
end
local threads = 0

setup = function(thread)
  thread:set("first", threads * 7)
  threads = threads + 1
end

init = function()
  at = first
end

request = function()
  at = at + 1
  return wrk.format("POST", "/api/search", { ["Content-Type"] = "application/json" }, bodies[(at % #bodies) + 1])
end

done = function(summary)
  io.write(string.format("non-2xx answers: %d, socket errors: %d\n", summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout))
end
