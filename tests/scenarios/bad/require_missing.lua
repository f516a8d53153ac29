-- expect: require("nope"): cannot open
-- a module that is not in lib/ beside the script
local common = require("nope")
return common
