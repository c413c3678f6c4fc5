// ConfigNode (engine/config_node.h): typed access to YAML with errors that read
// `file:line: key: problem`, and applyOverride for `quadsim run --set key=value`.
#include "engine/config/config_node.h"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "engine/core/errors.h"
#include "tests/test_support.h"

namespace quadsim {
namespace {

using test::inputError;

ConfigNode parse(const std::string& text) { return ConfigNode::parse(text, "cfg/x.yaml"); }

// ---------------------------------------------------------------------------- numbers

TEST(ConfigNodeNumbers, ReadsFiniteNumbers) {
  const ConfigNode root = parse("a: 1.5\nb: -2e-3\nc: 7\n");
  EXPECT_DOUBLE_EQ(root.require("a").asDouble(), 1.5);
  EXPECT_DOUBLE_EQ(root.require("b").asDouble(), -2e-3);
  EXPECT_DOUBLE_EQ(root.require("c").asDouble(), 7.0);
}

TEST(ConfigNodeNumbers, RejectsNan) {
  const ConfigNode root = parse("a: 1\nb: .nan\n");
  EXPECT_EQ(inputError([&] { root.require("b").asDouble(); }),
            "cfg/x.yaml:2: b: expected a finite number, got \".nan\"");
}

TEST(ConfigNodeNumbers, RejectsInfinities) {
  const ConfigNode root = parse("a: .inf\nb: -.inf\n");
  EXPECT_EQ(inputError([&] { root.require("a").asDouble(); }),
            "cfg/x.yaml:1: a: expected a finite number, got \".inf\"");
  EXPECT_EQ(inputError([&] { root.require("b").asDouble(); }),
            "cfg/x.yaml:2: b: expected a finite number, got \"-.inf\"");
}

TEST(ConfigNodeNumbers, RejectsStringsListsAndMaps) {
  const ConfigNode root = parse("s: heavy\nl: [1, 2]\nm: {x: 1}\n");
  EXPECT_EQ(inputError([&] { root.require("s").asDouble(); }),
            "cfg/x.yaml:1: s: expected a number, got \"heavy\"");
  EXPECT_EQ(inputError([&] { root.require("l").asDouble(); }),
            "cfg/x.yaml:2: l: expected a number, got a list");
  EXPECT_EQ(inputError([&] { root.require("m").asDouble(); }),
            "cfg/x.yaml:3: m: expected a number, got a map");
}

TEST(ConfigNodeNumbers, IntegersRejectFractionsAndWords) {
  const ConfigNode root = parse("i: 42\nf: 3.5\nw: seven\n");
  EXPECT_EQ(root.require("i").asInt(), 42);
  EXPECT_EQ(inputError([&] { root.require("f").asInt(); }),
            "cfg/x.yaml:2: f: expected an integer, got \"3.5\"");
  EXPECT_EQ(inputError([&] { root.require("w").asInt(); }),
            "cfg/x.yaml:3: w: expected an integer, got \"seven\"");
}

TEST(ConfigNodeNumbers, BoolsAcceptTrueFalseOnly) {
  const ConfigNode root = parse("t: true\nf: false\nm: maybe\nl: [true]\n");
  EXPECT_TRUE(root.require("t").asBool());
  EXPECT_FALSE(root.require("f").asBool());
  EXPECT_EQ(inputError([&] { root.require("m").asBool(); }),
            "cfg/x.yaml:3: m: expected true or false, got \"maybe\"");
  EXPECT_EQ(inputError([&] { root.require("l").asBool(); }),
            "cfg/x.yaml:4: l: expected true or false, got a list");
}

TEST(ConfigNodeNumbers, StringsMustBeScalars) {
  const ConfigNode root = parse("s: hello\nl: [a]\n");
  EXPECT_EQ(root.require("s").asString(), "hello");
  EXPECT_EQ(inputError([&] { root.require("l").asString(); }),
            "cfg/x.yaml:2: l: expected a string, got a list");
}

TEST(ConfigNodeNumbers, RangeHelpersNameTheValue) {
  const ConfigNode root = parse("zero: 0\nneg: -1\nbig: 12\nok: 0.5\n");
  EXPECT_EQ(inputError([&] { root.require("zero").positive(); }),
            "cfg/x.yaml:1: zero: must be positive, got 0");
  EXPECT_EQ(inputError([&] { root.require("neg").nonNegative(); }),
            "cfg/x.yaml:2: neg: must not be negative, got -1");
  EXPECT_EQ(inputError([&] { root.require("big").inRange(0, 10); }),
            "cfg/x.yaml:3: big: must be within [0, 10], got 12");
  EXPECT_DOUBLE_EQ(root.require("ok").inRange(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(root.require("zero").nonNegative(), 0.0);
}

// ---------------------------------------------------------------------------- vectors

TEST(ConfigNodeVector3, ReadsThreeNumbers) {
  const Eigen::Vector3d v = parse("v: [1, -2, 3.5]\n").require("v").asVector3();
  EXPECT_EQ(v, Eigen::Vector3d(1, -2, 3.5));
}

TEST(ConfigNodeVector3, RejectsWrongLengthAndShape) {
  const ConfigNode root = parse("two: [1, 2]\nfour: [1, 2, 3, 4]\nscalar: 5\nmap: {x: 1}\n");
  EXPECT_EQ(inputError([&] { root.require("two").asVector3(); }),
            "cfg/x.yaml:1: two: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(inputError([&] { root.require("four").asVector3(); }),
            "cfg/x.yaml:2: four: expected a list of 3 numbers, got a list of 4");
  EXPECT_EQ(inputError([&] { root.require("scalar").asVector3(); }),
            "cfg/x.yaml:3: scalar: expected a list of 3 numbers, got \"5\"");
  EXPECT_EQ(inputError([&] { root.require("map").asVector3(); }),
            "cfg/x.yaml:4: map: expected a list of 3 numbers, got a map");
}

TEST(ConfigNodeVector3, NamesTheBadElement) {
  // GIVEN a block list whose second element is not a number, on its own line
  const ConfigNode root = parse("v:\n  - 1\n  - x\n  - 3\n");
  EXPECT_EQ(inputError([&] { root.require("v").asVector3(); }),
            "cfg/x.yaml:3: v[1]: expected a number, got \"x\"");
}

// ---------------------------------------------------------------------------- maps

TEST(ConfigNodeMaps, UnknownKeyNamesTheKeyAndItsLine) {
  const ConfigNode root = parse("a: 1\ninner:\n  b: 2\n  zz: 3\n");
  EXPECT_EQ(inputError([&] { root.expectMap({"a", "inner"}); }), "(no error)");
  EXPECT_EQ(inputError([&] { root.require("inner").expectMap({"b", "c"}); }),
            "cfg/x.yaml:4: inner.zz: unknown key (allowed: b, c)");
  EXPECT_EQ(inputError([&] { root.expectMap({"a"}); }),
            "cfg/x.yaml:2: inner: unknown key (allowed: a)");
}

TEST(ConfigNodeMaps, ExpectMapRejectsNonMaps) {
  EXPECT_EQ(inputError([] { parse("- 1\n- 2\n").expectMap({"a"}); }),
            "cfg/x.yaml:1: (top level): expected a map, got a list");
  const ConfigNode root = parse("a: 3\n");
  EXPECT_EQ(inputError([&] { root.require("a").expectMap({"x"}); }),
            "cfg/x.yaml:1: a: expected a map, got \"3\"");
}

TEST(ConfigNodeMaps, MissingKeyIsReportedAtItsParent) {
  const ConfigNode root = parse("a: 1\ninner:\n  b: 2\n");
  EXPECT_EQ(inputError([&] { root.require("mass_kg"); }),
            "cfg/x.yaml:1: mass_kg: missing (required)");
  EXPECT_EQ(inputError([&] { root.require("inner").require("c"); }),
            "cfg/x.yaml:3: inner.c: missing (required)");
}

TEST(ConfigNodeMaps, GetWithFallbacksAndKeysInFileOrder) {
  const ConfigNode root = parse("z: 1\na: true\nm: name\nv: [1, 2, 3]\n");
  EXPECT_TRUE(root.has("z"));
  EXPECT_FALSE(root.has("nope"));
  EXPECT_TRUE(root.get("nope").isNull());
  EXPECT_DOUBLE_EQ(root.getDouble("z", 5), 1.0);
  EXPECT_DOUBLE_EQ(root.getDouble("nope", 5), 5.0);
  EXPECT_TRUE(root.getBool("a", false));
  EXPECT_FALSE(root.getBool("nope", false));
  EXPECT_EQ(root.getString("m", "x"), "name");
  EXPECT_EQ(root.getString("nope", "x"), "x");
  EXPECT_EQ(root.getVector3("v", Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.getVector3("nope", Eigen::Vector3d::Ones()), Eigen::Vector3d::Ones());
  EXPECT_EQ(root.keys(), (std::vector<std::string>{"z", "a", "m", "v"}));
}

TEST(ConfigNodeSequences, SizeIndexAndKeyPaths) {
  const ConfigNode root = parse("list:\n  - {a: 1}\n  - {a: 2}\nnot_list: 3\n");
  const ConfigNode list = root.require("list");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].keyPath(), "list[1]");
  EXPECT_EQ(list[1].require("a").keyPath(), "list[1].a");
  EXPECT_EQ(list[1].line(), 3);
  EXPECT_EQ(inputError([&] { list[2]; }), "cfg/x.yaml:2: list: no element 2");
  EXPECT_EQ(inputError([&] { root.require("not_list").size(); }),
            "cfg/x.yaml:4: not_list: expected a list, got \"3\"");
}

TEST(ConfigNodeMaps, AnAbsentKeyIsANodeThatCanBeAskedAnything) {
  // yaml-cpp's stand-in for a missing key threw InvalidNode ("invalid node; first invalid
  // key") from every accessor; an absent key is now an undefined node of its own.
  const ConfigNode root = parse("controller: {type: external}\n");
  const ConfigNode link = root.get("controller").get("link");
  EXPECT_TRUE(link.isNull());
  EXPECT_FALSE(link.has("rate_hz"));
  EXPECT_FALSE(link.isMap());
  EXPECT_EQ(inputError([&] { link.get("rate_hz"); }), "cfg/x.yaml:1: controller.link: expected a map, got nothing");
  EXPECT_EQ(inputError([&] { link.asString(); }), "cfg/x.yaml:1: controller.link: expected a string, got nothing");
}

TEST(ConfigNodeMaps, AssignmentRebindsAndNeverWritesIntoTheFile) {
  // yaml-cpp's Node::operator= copies the value into the node it refers to: assigning one
  // ConfigNode to another must not overwrite the file's content.
  const ConfigNode root = parse("a: 1\nb: 2\n");
  ConfigNode n = root.get("a");
  n = root.get("b");
  EXPECT_EQ(n.asString(), "2");
  EXPECT_EQ(n.keyPath(), "b");
  EXPECT_EQ(n.line(), 2);
  EXPECT_EQ(root.get("a").asString(), "1");
  std::optional<ConfigNode> kept = root.get("a");
  kept = root.get("b");
  EXPECT_EQ(root.get("a").asString(), "1");
}

TEST(ConfigNodeMaps, AKeyGivenTwiceIsRefusedAtTheSecond) {
  // YAML forbids it; yaml-cpp would silently read the first.
  EXPECT_EQ(inputError([] { parse("a: 1\nb: 2\na: 3\n").expectMap({"a", "b"}); }),
            "cfg/x.yaml:3: a: given twice (first on line 1)");
  EXPECT_EQ(inputError([] { parse("x: {at_s: 1, at_s: 2}\n").get("x").expectMap({"at_s"}); }),
            "cfg/x.yaml:1: x.at_s: given twice (first on line 1)");
}

// ---------------------------------------------------------------------------- strings

TEST(ConfigNodeStrings, TextMustBeUtf8) {
  // What reaches summary.json must be UTF-8 (the JSON writer throws on anything else).
  const ConfigNode root = parse("ok: \"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81\"\n"
                                "latin1: \"caf\xe9\"\n"
                                "overlong: \"\xc0\xaf\"\n"
                                "surrogate: \"\xed\xa0\x80\"\n"
                                "too_high: \"\xf4\x90\x80\x80\"\n"
                                "cut: \"ab\xe2\x82\"\n");
  EXPECT_EQ(root.get("ok").asString(), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81");
  EXPECT_EQ(inputError([&] { root.get("latin1").asString(); }),
            "cfg/x.yaml:2: latin1: is not valid UTF-8 (byte 0xe9 at offset 3): quadsim's files and outputs are UTF-8 "
            "text");
  for (const char* key : {"overlong", "surrogate", "too_high"})
    EXPECT_NE(inputError([&] { root.get(key).asString(); }).find("is not valid UTF-8 (byte 0x"), std::string::npos)
        << key;
  EXPECT_NE(inputError([&] { root.get("cut").asString(); }).find("(byte 0xe2 at offset 2)"), std::string::npos);
  EXPECT_EQ(firstInvalidUtf8("plain"), std::string::npos);
  EXPECT_EQ(firstInvalidUtf8("\xe2\x82\xac\xff"), 3u);
}

TEST(ConfigNodeStrings, FileNamesAreOneNameOfAtMost255Bytes) {
  const std::string longest(255, 'n');
  const ConfigNode root = parse("ok: " + longest + "\nlong: " + longest + "x\nempty: \"\"\ndot: \"..\"\n" +
                                "slash: a/b\ntab: \"a\\tb\"\n");
  EXPECT_EQ(root.get("ok").asFileName(), longest);
  EXPECT_EQ(inputError([&] { root.get("long").asFileName(); }),
            "cfg/x.yaml:2: long: is 256 bytes long, more than the 255 a file name may have (it names the output "
            "folder)");
  EXPECT_EQ(inputError([&] { root.get("empty").asFileName(); }), "cfg/x.yaml:3: empty: must not be empty");
  EXPECT_EQ(inputError([&] { root.get("dot").asFileName(); }), "cfg/x.yaml:4: dot: \"..\" cannot be a file name");
  EXPECT_EQ(inputError([&] { root.get("slash").asFileName(); }),
            "cfg/x.yaml:5: slash: \"a/b\" holds a '/': it must be a single file name (it names the output folder)");
  EXPECT_EQ(inputError([&] { root.get("tab").asFileName(); }),
            "cfg/x.yaml:6: tab: holds the control character 0x09 at offset 1: it must be a plain file name (it names "
            "the output folder)");
}

TEST(ConfigNodeNumbers, SecondsAreBoundedBy1e7) {
  const ConfigNode root = parse("a: 1e7\nb: 1.5e7\nc: 0\n");
  EXPECT_DOUBLE_EQ(root.get("a").positiveSeconds(), 1e7);
  EXPECT_EQ(inputError([&] { root.get("b").nonNegativeSeconds(); }),
            "cfg/x.yaml:2: b: must be at most 1e7 s (115 days), got 1.5e7");
  EXPECT_DOUBLE_EQ(root.get("c").nonNegativeSeconds(), 0);
  EXPECT_EQ(inputError([&] { root.get("c").positiveSeconds(); }), "cfg/x.yaml:3: c: must be positive, got 0");
}

// ---------------------------------------------------------------------------- files

TEST(ConfigNodeFiles, YamlSyntaxErrorGivesTheLine) {
  EXPECT_EQ(inputError([] { parse("a: 1\nb: [1, 2\nc: 3\n"); }).rfind("cfg/x.yaml:", 0), 0u);
  EXPECT_EQ(inputError([] { parse("a: 1\n  b: 2\n"); }),
            "cfg/x.yaml:2: YAML syntax error: illegal map value");
}

TEST(ConfigNodeFiles, SyntaxErrorMessageHasALineNumber) {
  const std::string msg = inputError([] { parse("a: 1\nb: 2\nc: [1, 2\nd: 4\n"); });
  // "cfg/x.yaml:<n>: YAML syntax error: ..." with n on or after the unclosed list.
  ASSERT_EQ(msg.rfind("cfg/x.yaml:", 0), 0u) << msg;
  const int line = std::stoi(msg.substr(std::string("cfg/x.yaml:").size()));
  EXPECT_GE(line, 3) << msg;
  EXPECT_NE(msg.find(": YAML syntax error: "), std::string::npos) << msg;
}

TEST(ConfigNodeFiles, MissingFileIsNamed) {
  EXPECT_EQ(inputError([] { ConfigNode::loadFile("no/such/file.yaml"); }),
            "no/such/file.yaml: cannot open file");
}

TEST(ConfigNodeFiles, ErrorCarriesItsParts) {
  try {
    parse("a: 1\nb: x\n").require("b").asDouble();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cfg/x.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "b");
    EXPECT_EQ(e.problem(), "expected a number, got \"x\"");
  }
}

// ---------------------------------------------------------------------------- --set

TEST(ConfigNodeOverride, AValueThatContainsItselfIsRefused) {
  // `&a [*a]` is a list holding itself: copying it recursed until the stack overflowed.
  YAML::Node root = YAML::Load("a: 1\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "initial=&a [*a]"); }),
            "--set: initial: value nests deeper than 32 levels (an alias to itself?)");
}

TEST(ConfigNodeOverride, SetsANestedScalar) {
  YAML::Node root = YAML::Load("a: {b: 1, c: 2}\n");
  applyOverride(root, "a.b=5");
  EXPECT_EQ(root["a"]["b"].as<int>(), 5);
  EXPECT_EQ(root["a"]["c"].as<int>(), 2);
}

TEST(ConfigNodeOverride, SetsAList) {
  YAML::Node root = YAML::Load("x: [1, 1, 1]\n");
  applyOverride(root, "x=[0,0,10]");
  ASSERT_TRUE(root["x"].IsSequence());
  ASSERT_EQ(root["x"].size(), 3u);
  EXPECT_EQ(root["x"][2].as<double>(), 10.0);
}

TEST(ConfigNodeOverride, SetsAMapValue) {
  YAML::Node root = YAML::Load("name: s\n");
  applyOverride(root, "controller={type: open_loop}");
  EXPECT_EQ(root["controller"]["type"].as<std::string>(), "open_loop");
}

TEST(ConfigNodeOverride, IndexesIntoSequences) {
  YAML::Node root = YAML::Load(
      "timeline:\n  - {at_s: 0, motors: [0, 0, 0, 0]}\n  - {at_s: 1, motors: [0, 0, 0, 0]}\n");
  applyOverride(root, "timeline[1].motors=[0.1, 0.2, 0.3, 0.4]");
  EXPECT_EQ(root["timeline"][1]["motors"][3].as<double>(), 0.4);
  EXPECT_EQ(root["timeline"][0]["motors"][3].as<double>(), 0.0);
  applyOverride(root, "timeline[0].motors[2]=0.9");
  EXPECT_EQ(root["timeline"][0]["motors"][2].as<double>(), 0.9);
}

TEST(ConfigNodeOverride, AddsAKeyToAnExistingMap) {
  YAML::Node root = YAML::Load("a: {b: 1}\n");
  applyOverride(root, "a.c=2");
  EXPECT_EQ(root["a"]["c"].as<int>(), 2);
}

TEST(ConfigNodeOverride, CreatesMissingParentMaps) {
  // `quadsim run --help` advertises --set initial.position_m=[0,0,10], which must work for
  // a scenario that has no initial: block yet.
  YAML::Node root = YAML::Load("name: s\nduration_s: 1\n");
  EXPECT_NO_THROW(applyOverride(root, "initial.position_m=[0,0,10]"));
  ASSERT_TRUE(root["initial"].IsMap());
  EXPECT_EQ(root["initial"]["position_m"][2].as<double>(), 10.0);
}

TEST(ConfigNodeOverride, RejectsAnAssignmentWithoutEquals) {
  YAML::Node root = YAML::Load("a: 1\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "duration_s"); }),
            "--set: duration_s: expected key.path=value");
  EXPECT_EQ(inputError([&] { applyOverride(root, "=5"); }), "--set: =5: expected key.path=value");
}

TEST(ConfigNodeOverride, RejectsAnIndexOutOfRange) {
  YAML::Node root = YAML::Load("timeline:\n  - {at_s: 0}\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "timeline[3].at_s=1"); }),
            "--set: timeline[3].at_s: no element [3]");
  EXPECT_EQ(inputError([&] { applyOverride(root, "timeline[1]=1"); }),
            "--set: timeline[1]: no element [1]");
}

TEST(ConfigNodeOverride, RejectsAnIndexIntoAMap) {
  YAML::Node root = YAML::Load("a: {b: 1}\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "a[0]=1"); }), "--set: a[0]: no element [0]");
}

TEST(ConfigNodeOverride, RejectsAPathThroughAScalar) {
  YAML::Node root = YAML::Load("duration_s: 5\na: {b: 1}\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "duration_s.x=1"); }),
            "--set: duration_s.x: \"x\" is inside a value that is not a map");
  EXPECT_EQ(inputError([&] { applyOverride(root, "a.b.c.d=1"); }),
            "--set: a.b.c.d: \"c\" is inside a value that is not a map");
}

TEST(ConfigNodeOverride, RejectsMalformedPathsAndValues) {
  YAML::Node root = YAML::Load("timeline: [{at_s: 0}]\n");
  EXPECT_EQ(inputError([&] { applyOverride(root, "timeline[0.at_s=1"); }),
            "--set: timeline[0.at_s: unclosed [");
  EXPECT_EQ(inputError([&] { applyOverride(root, "timeline[x].at_s=1"); }),
            "--set: timeline[x].at_s: index is not a number");
  EXPECT_EQ(inputError([&] { applyOverride(root, "...=1"); }), "--set: ...: empty key");
  const std::string bad_value = inputError([&] { applyOverride(root, "a=[1, 2"); });
  EXPECT_EQ(bad_value.rfind("--set: a: value is not valid YAML: ", 0), 0u) << bad_value;
}

TEST(ConfigNodeOverride, ValuesSetOnTheCommandLineReportNoLine) {
  // GIVEN a file whose `a:` map is on line 2 and whose list is on line 4
  ConfigNode root = parse("name: s\na:\n  b: 1\nv: [1, 2, 3]\n");
  // WHEN --set replaces values with bad ones
  applyOverride(root.yaml(), "a.b=oops");
  applyOverride(root.yaml(), "v=[1, 2]");
  applyOverride(root.yaml(), "w={x: [1, y, 3]}");
  // THEN the messages name the file and key but claim no line of the file
  EXPECT_EQ(inputError([&] { root.require("a").require("b").asDouble(); }),
            "cfg/x.yaml: a.b: expected a number, got \"oops\"");
  EXPECT_EQ(inputError([&] { root.require("v").asVector3(); }),
            "cfg/x.yaml: v: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(inputError([&] { root.require("w").require("x").asVector3(); }),
            "cfg/x.yaml: w.x[1]: expected a number, got \"y\"");
  EXPECT_EQ(root.require("a").require("b").line(), 0);
  // AND values from the file still carry their lines
  EXPECT_EQ(root.require("name").line(), 1);
}

}  // namespace
}  // namespace quadsim
