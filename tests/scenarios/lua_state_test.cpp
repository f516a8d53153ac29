// The Lua sandbox: what is open, the restricted require for lib/<name>.lua, text-only load.

#include "scenarios/lua_state.h"

#include <gtest/gtest.h>
#include <lua.hpp>

#include <filesystem>
#include <fstream>

#include "core/input_error.h"

namespace fs = std::filesystem;

namespace hapsim::scenarios {
namespace {

// a fresh folder with a lib/ beside where the script would be
fs::path scriptDir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("lua_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "lib");
  return dir;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// the InputError message a script gives (empty when it runs)
std::string errorOf(LuaState& lua, const fs::path& script) {
  try {
    lua.runFile(script.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LuaSandbox, OnlyTheSafeLibrariesAreOpen) {
  LuaState lua;
  lua.runString(
      "return io == nil and os == nil and package == nil and debug == nil and dofile == nil and "
      "loadfile == nil and string ~= nil and table ~= nil and math ~= nil",
      "open.lua");
  EXPECT_TRUE(lua_toboolean(lua.L(), -1));
}

TEST(LuaSandbox, LoadTakesTextButNotBinaryChunks) {
  LuaState lua;
  lua.runString("return load('return 6 * 7')()", "text.lua");
  EXPECT_EQ(lua_tointeger(lua.L(), -1), 42);
  // an explicit "b" mode and an explicit nil env do not get around it
  lua.runString(
      "local f, err = load(string.dump(function() return 1 end), 'dumped', 'b', nil) "
      "return err",
      "binary.lua");
  ASSERT_TRUE(lua_isstring(lua.L(), -1));
  EXPECT_NE(std::string(lua_tostring(lua.L(), -1)).find("binary"), std::string::npos);
  // an env given as the fourth argument still applies
  lua.runString("return load('return x', 'env', 't', { x = 5 })()", "env.lua");
  EXPECT_EQ(lua_tointeger(lua.L(), -1), 5);
}

TEST(LuaRequire, LoadsALibModuleOnceAndReturnsTheCachedValue) {
  const fs::path dir = scriptDir("cache");
  writeText(dir / "lib" / "util.lua",
            "loads = (loads or 0) + 1\nreturn { twice = function(x) return 2 * x end }\n");
  writeText(dir / "main.lua",
            "local a = require('util')\nlocal b = require('util')\n"
            "return { same = rawequal(a, b), loads = loads, v = a.twice(21) }\n");
  LuaState lua;
  lua.runFile((dir / "main.lua").string());
  lua_State* L = lua.L();
  lua_getfield(L, -1, "same");
  EXPECT_TRUE(lua_toboolean(L, -1));
  lua_getfield(L, -2, "loads");
  EXPECT_EQ(lua_tointeger(L, -1), 1);
  lua_getfield(L, -3, "v");
  EXPECT_EQ(lua_tointeger(L, -1), 42);
  ASSERT_EQ(lua.modules().size(), 1u);
  EXPECT_EQ(lua.modules()[0].name, "util");
  EXPECT_EQ(lua.modules()[0].chunk, (dir / "lib" / "util.lua").string());
  EXPECT_NE(lua.modules()[0].text.find("twice"), std::string::npos);
}

TEST(LuaRequire, AModuleThatReturnsNothingIsTrueAndModulesMayRequireModules) {
  const fs::path dir = scriptDir("nested");
  writeText(dir / "lib" / "inner.lua", "seen_inner = true\n");
  writeText(dir / "lib" / "outer.lua", "return { inner = require('inner') }\n");
  writeText(dir / "main.lua", "return require('outer').inner == true and seen_inner\n");
  LuaState lua;
  lua.runFile((dir / "main.lua").string());
  EXPECT_TRUE(lua_toboolean(lua.L(), -1));
  ASSERT_EQ(lua.modules().size(), 2u);
  EXPECT_EQ(lua.modules()[0].name, "outer");
  EXPECT_EQ(lua.modules()[1].name, "inner");
}

TEST(LuaRequire, NamesThatAreNotPlainModuleNamesAreRefusedWithTheCallersLine) {
  const fs::path dir = scriptDir("names");
  writeText(dir / "secret.lua", "return 1\n");
  for (const char* name : {"../secret", "lib/util", "util.lua", "", "/etc/passwd", "a b"}) {
    writeText(dir / "main.lua", std::string("local x = 1\nreturn require('") + name + "')\n");
    LuaState lua;
    const std::string err = errorOf(lua, dir / "main.lua");
    EXPECT_EQ(err.rfind((dir / "main.lua").string() + ":2: require(\"" + name +
                            "\"): expected a "
                            "module name of letters, digits and _",
                        0),
              0u)
        << err;
  }
  // a table is not a name at all
  writeText(dir / "main.lua", "return require({})\n");
  LuaState lua;
  EXPECT_NE(errorOf(lua, dir / "main.lua").find("bad argument #1 to 'require'"), std::string::npos);
}

TEST(LuaRequire, AMissingModuleNamesTheFileItLookedFor) {
  const fs::path dir = scriptDir("missing");
  writeText(dir / "main.lua", "return require('nope')\n");
  LuaState lua;
  const std::string err = errorOf(lua, dir / "main.lua");
  EXPECT_EQ(err, (dir / "main.lua").string() + ":1: require(\"nope\"): cannot open " +
                     (dir / "lib" / "nope.lua").string() +
                     " (expected a module in lib/ beside the script)");
}

TEST(LuaRequire, ErrorsInsideAModuleNameTheModulesFileAndLine) {
  const fs::path dir = scriptDir("errors");
  const std::string lib = (dir / "lib").string();
  writeText(dir / "lib" / "broken.lua", "local t = {}\nerror('boom')\n");
  writeText(dir / "lib" / "syntax.lua", "return {\n  x = ,\n}\n");
  writeText(dir / "lib" / "a.lua", "return require('b')\n");
  writeText(dir / "lib" / "b.lua", "return require('a')\n");
  const std::pair<const char*, std::string> cases[] = {
      {"broken", lib + "/broken.lua:2: boom"},
      {"syntax", lib + "/syntax.lua:2: unexpected symbol near ','"},
      {"a", lib + "/b.lua:1: require(\"a\"): circular require (the module is still loading)"},
  };
  for (const auto& [name, expected] : cases) {
    writeText(dir / "main.lua", std::string("return require('") + name + "')\n");
    LuaState lua;
    EXPECT_EQ(errorOf(lua, dir / "main.lua"), expected);
  }
}

// Lua shortens a chunk's name past LUA_IDSIZE (60) characters; the messages still name the
// whole path, for the script, its modules, syntax errors and errors in later calls.
TEST(LuaErrors, NameTheWholePathHoweverLongItIs) {
  const fs::path dir = scriptDir("a_folder_name_long_enough_to_push_every_path_past_sixty_chars");
  const std::string main = (dir / "main.lua").string();
  const std::string lib = (dir / "lib").string();
  ASSERT_GT(main.size(), 60u);
  writeText(dir / "lib" / "broken.lua", "local t = {}\nerror('boom')\n");
  writeText(dir / "lib" / "syntax.lua", "return {\n  x = ,\n}\n");
  const std::pair<std::string, std::string> cases[] = {
      {"local x = 1\nerror('top')\n", main + ":2: top"},
      {"return {\n\n  y = ,\n}\n", main + ":3: unexpected symbol near ','"},
      {"return require('broken')\n", lib + "/broken.lua:2: boom"},
      {"return require('syntax')\n", lib + "/syntax.lua:2: unexpected symbol near ','"},
  };
  for (const auto& [text, expected] : cases) {
    writeText(dir / "main.lua", text);
    LuaState lua;
    EXPECT_EQ(errorOf(lua, dir / "main.lua"), expected);
  }
  // a function the script returned, called later (as the runner calls on_tick)
  writeText(dir / "main.lua", "return function(t)\n  error('late at ' .. t)\nend\n");
  LuaState lua;
  lua.runFile(main);
  lua_pushinteger(lua.L(), 3);
  std::string err;
  try {
    lua.call(1, 0);
  } catch (const InputError& e) {
    err = e.what();
  }
  EXPECT_EQ(err, main + ":2: late at 3");
}

TEST(LuaRequire, BinaryModulesAreRefused) {
  const fs::path dir = scriptDir("binary");
  LuaState dumper;
  dumper.runString("return string.dump(function() return 1 end)", "dump.lua");
  size_t n = 0;
  const char* bytes = lua_tolstring(dumper.L(), -1, &n);
  writeText(dir / "lib" / "bin.lua", std::string(bytes, n));
  writeText(dir / "main.lua", "return require('bin')\n");
  LuaState lua;
  const std::string err = errorOf(lua, dir / "main.lua");
  EXPECT_EQ(
      err.rfind((dir / "lib" / "bin.lua").string() + ": precompiled chunks are not accepted", 0),
      0u)
      << err;
}

TEST(LuaRequire, ModulesRunUnderTheSameInstructionBudget) {
  const fs::path dir = scriptDir("budget");
  writeText(dir / "lib" / "spin.lua", "while true do end\n");
  writeText(dir / "main.lua", "return require('spin')\n");
  LuaLimits limits;
  limits.instructions = 1'000'000;
  LuaState lua(0, limits);
  EXPECT_NE(errorOf(lua, dir / "main.lua").find("instruction budget exhausted"), std::string::npos);
}

TEST(LuaRequire, RunStringLooksInTheGivenFolder) {
  const fs::path dir = scriptDir("string");
  writeText(dir / "lib" / "k.lua", "return 7\n");
  LuaState lua;
  lua.runString("return require('k')", "inline.lua", dir.string());
  EXPECT_EQ(lua_tointeger(lua.L(), -1), 7);
}

TEST(LuaSandbox, ABomAndAShebangLineAreSkippedAndLinesStayTheFiles) {
  LuaState lua;
  try {
    lua.runString("\xEF\xBB\xBF#!/usr/bin/env hapsim\nlocal x = 1\nerror('three')\n", "sh.lua");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sh.lua:3: three");
  }
}

TEST(LuaSandbox, APrecompiledScriptIsRefused) {
  LuaState dumper;
  dumper.runString("return string.dump(function() return 1 end)", "dump.lua");
  const std::string bytes = luaString(dumper.L(), -1);
  LuaState lua;
  try {
    lua.runString(bytes, "bin.lua");
    FAIL() << "bytecode ran";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "bin.lua: precompiled chunks are not accepted (expected Lua source text)");
  }
}

TEST(LuaSandbox, TheMemoryCapIsAnErrorAndTheStateLivesOn) {
  LuaLimits limits;
  limits.memory_bytes = 8u << 20;
  LuaState lua(0, limits);
  try {
    lua.runString("local s = 'x' while true do s = s .. s end", "grow.lua");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "grow.lua: memory limit of 8 MB exceeded (a script may hold at most that; "
                 "HAPSIM_LUA_MEMORY_MB sets the limit)");
  }
  // what the script held is garbage now: a modest call still runs under the same cap
  lua.runString("return #string.rep('y', 1000000)", "small.lua");
  EXPECT_EQ(lua_tointeger(lua.L(), -1), 1000000);
}

TEST(LuaSandbox, FinalizersAreRefusedAndOtherMetatablesWork) {
  LuaState lua;
  try {
    lua.runString("setmetatable({}, { __gc = function() end })", "gc.lua");
    FAIL() << "a finalizer was set";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gc.lua:1: setmetatable: __gc finalizers are not allowed"),
              std::string::npos)
        << e.what();
  }
  lua.runString("return setmetatable({}, { __index = function() return 5 end }).anything",
                "ok.lua");
  EXPECT_EQ(lua_tointeger(lua.L(), -1), 5);
}

TEST(LuaSandbox, FieldReadsRunMetamethodsProtected) {
  LuaState lua;
  lua.runString(
      "return setmetatable({ a = 1 }, { __index = function(t, k) error('no ' .. k) end })",
      "meta.lua");
  EXPECT_EQ(lua.getField(-1, "a"), LUA_TNUMBER);
  lua_pop(lua.L(), 1);
  try {
    lua.getField(-1, "b");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "meta.lua:1: no b");
  }
}

TEST(LuaSandbox, ANonStringErrorNamesItsLine) {
  LuaState lua;
  try {
    lua.runString("local x = 1\nerror({})\n", "tbl.lua");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "tbl.lua:2: error object is a table value (expected a string message)");
  }
}

}  // namespace
}  // namespace hapsim::scenarios
