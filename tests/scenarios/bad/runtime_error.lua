-- expect: runtime_error.lua:2: attempt to
local x = nil + 1
return {}
