-- expect: syntax_error.lua:3:
return {
  name = "x" "y",
}
