-- expect: memory limit of 32 MB exceeded
-- env: HAPSIM_LUA_MEMORY_MB=32
-- String doubling: the allocator's cap stops it.
local s = "x"
while true do s = s .. s end
