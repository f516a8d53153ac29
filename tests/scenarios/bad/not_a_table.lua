-- expect: expected the script to return a scenario table, got string
return "hills"
