#include "parameters.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

namespace haptic_exploration::nodes {
namespace {

// Shaped like the core's config structs: in-class defaults, validate() naming the field.
struct DemoParams {
  double t_trav_m = 0.12;
  float f_trav_N = 2.0f;
  int n_cl_thr = 10;
  std::size_t max_samples = 500;
  bool learning = true;
  std::string descriptor = "ab";
  std::vector<double> torque_nm = {0.0, 0.17};

  std::string validate() const {
    if (!(t_trav_m > 0.0)) return "t_trav_m must be > 0, got " + std::to_string(t_trav_m);
    return {};
  }
};

template <class V>
void visitFields(V& v, DemoParams& p) {
  v("t_trav_m", p.t_trav_m);
  v("f_trav_N", p.f_trav_N);
  v("n_cl_thr", p.n_cl_thr);
  v("max_samples", p.max_samples);
  v("learning", p.learning);
  v("descriptor", p.descriptor);
  v("torque_nm", p.torque_nm);
}

struct OptionalParams {
  double x = 1.0;
  std::optional<std::string> validate() const {
    if (x < 0.0) return "x must be >= 0";
    return std::nullopt;
  }
};

XmlRpc::XmlRpcValue tree() {
  XmlRpc::XmlRpcValue v;
  v["t_trav_m"] = 0.2;
  v["f_trav_N"] = 3;  // an int where a float is expected: YAML's "3"
  v["learning"] = false;
  v["descriptor"] = std::string("hist");
  v["torque_nm"][0] = 0.0;
  v["torque_nm"][1] = 1;
  v["torque_nm"][2] = 0.34;
  v["map"]["cell_size_m"] = 0.1;
  v["map"]["cel_size_m"] = 0.1;  // misspelt
  v["typo_top"] = 1;
  return v;
}

TEST(ParamReader, UnsetKeysKeepTheCoreDefaults) {
  ParamReader reader(XmlRpc::XmlRpcValue(), "/node");
  DemoParams p;
  visitFields(reader, p);
  const DemoParams defaults;
  EXPECT_EQ(p.t_trav_m, defaults.t_trav_m);
  EXPECT_EQ(p.f_trav_N, defaults.f_trav_N);
  EXPECT_EQ(p.max_samples, defaults.max_samples);
  EXPECT_EQ(p.descriptor, defaults.descriptor);
  EXPECT_EQ(p.torque_nm, defaults.torque_nm);
  EXPECT_TRUE(reader.unreadKeys().empty());
}

TEST(ParamReader, SetKeysOverrideAndIntsWidenToFloatingPoint) {
  ParamReader reader(tree(), "/node");
  DemoParams p;
  visitFields(reader, p);
  EXPECT_DOUBLE_EQ(p.t_trav_m, 0.2);
  EXPECT_FLOAT_EQ(p.f_trav_N, 3.0f);
  EXPECT_EQ(p.n_cl_thr, 10);  // not set
  EXPECT_FALSE(p.learning);
  EXPECT_EQ(p.descriptor, "hist");
  EXPECT_EQ(p.torque_nm, (std::vector<double>{0.0, 1.0, 0.34}));
}

TEST(ParamReader, NamesEveryKeyNobodyReadWithItsFullName) {
  ParamReader reader(tree(), "/node/");
  DemoParams p;
  visitFields(reader, p);
  {
    ParamReader::Scope scope(reader, "map");
    double cell_size_m = 0.05;
    reader("cell_size_m", cell_size_m);
    EXPECT_DOUBLE_EQ(cell_size_m, 0.1);
  }
  EXPECT_EQ(reader.unreadKeys(),
            (std::vector<std::string>{"/node/map/cel_size_m", "/node/typo_top"}));
  reader.markRead("typo_top");
  reader.markRead("map");  // a whole namespace another component consumes
  EXPECT_TRUE(reader.unreadKeys().empty());
  EXPECT_EQ(reader.warnUnread(), 0u);
}

TEST(ParamReader, WrongTypesThrowNamingTheParameter) {
  XmlRpc::XmlRpcValue v;
  v["learning"] = 1;
  v["n_cl_thr"] = 2.5;
  v["max_samples"] = -3;
  v["descriptor"] = 4;
  v["torque_nm"] = 0.1;
  v["sub"]["x"] = 1.0;
  ParamReader reader(v, "/explorer");
  bool b = true;
  int i = 0;
  std::size_t n = 0;
  std::string s;
  std::vector<double> list;
  double d = 0.0;
  try {
    reader.read("learning", b);
    FAIL() << "an int is not a bool";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/explorer/learning"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reader.read("n_cl_thr", i), ParamError);
  EXPECT_THROW(reader.read("max_samples", n), ParamError);
  EXPECT_THROW(reader.read("descriptor", s), ParamError);
  EXPECT_THROW(reader.read("torque_nm", list), ParamError);
  EXPECT_THROW(reader.read("sub", d), ParamError);      // a namespace, not a value
  EXPECT_THROW(reader.read("sub/x/y", d), ParamError);  // a path through a leaf
  EXPECT_TRUE(b);                                       // untouched on error
}

TEST(ParamReader, NonStructTreeIsRefused) {
  EXPECT_THROW(ParamReader(XmlRpc::XmlRpcValue(3.0), "/node"), ParamError);
}

TEST(RequireValid, TurnsValidateMessagesIntoParamErrorsNamingTheField) {
  DemoParams p;
  EXPECT_NO_THROW(requireValid(p, "/mapper"));
  p.t_trav_m = -1.0;
  try {
    requireValid(p, "/mapper");
    FAIL() << "invalid parameters passed";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/mapper: t_trav_m"), std::string::npos) << e.what();
  }
  OptionalParams q;
  EXPECT_NO_THROW(requireValid(q, "q"));
  q.x = -1.0;
  EXPECT_THROW(requireValid(q, "q"), ParamError);
}

}  // namespace
}  // namespace haptic_exploration::nodes
