-- expect: io_open.lua:3: attempt to index a nil value (global 'io')
-- the sandbox has no io library
local f = io.open("/etc/passwd")
return { terrain = { generate = { kind = "flat" } }, start = { x = 0, y = 0 }, goal = { x = 1, y = 0 } }
