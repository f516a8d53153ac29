-- expect: require_path.lua:3: require("../hills"): expected a module name of letters, digits and _
-- require takes a module name, never a path out of lib/
local hills = require("../hills")
return hills
