// log.csv's schema (sim/log_schema.h): its columns for a scenario, and the documentation's column
// table (docs/file-formats.md) against it.
#include "sim/log_schema.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scenario.h"
#include "tests/sim/sim_test_util.h"

namespace helisim::sim {
namespace {

/// The units as the docs spell them.
std::string DocUnit(std::string u) {
  const std::pair<std::string, std::string> spell[] = {{"m/s^2", "m/s²"}, {"uT", "µT"}};
  for (const auto& [a, b] : spell)
    if (u == a) u = b;
  return u;
}

/// (names, unit) of every row of the table under "| column | unit | meaning |".
std::vector<std::pair<std::vector<std::string>, std::string>> DocsColumnTable() {
  std::ifstream in(std::string(HELISIM_SOURCE_DIR) + "/docs/file-formats.md");
  std::string line;
  bool in_table = false;
  std::vector<std::pair<std::vector<std::string>, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.rfind("| column | unit | meaning |", 0) == 0) {
      in_table = true;
      std::getline(in, line);  // |---|
      continue;
    }
    if (!in_table) continue;
    if (line.empty() || line[0] != '|') break;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(cell);
    if (cells.size() < 3) continue;
    std::vector<std::string> names;
    const std::regex name_re("`([^`]+)`");
    for (std::sregex_iterator it(cells[0].begin(), cells[0].end(), name_re), end; it != end; ++it)
      names.push_back((*it)[1]);
    std::string unit = cells[1];
    unit = unit.substr(unit.find_first_not_of(' '));
    unit = unit.substr(0, unit.find_last_not_of(' ') + 1);
    rows.push_back({names, unit});
  }
  return rows;
}

TEST(LogSchema, TheDocsColumnTableAgreesWithTheSchema) {
  std::vector<std::pair<std::string, std::string>> documented;
  for (const auto& [names, unit] : DocsColumnTable())
    for (const auto& n : names) documented.push_back({n, unit});
  ASSERT_GT(documented.size(), 50u) << "the table in docs/file-formats.md was not found";
  std::vector<std::pair<std::string, std::string>> declared;
  for (const auto& f : BaseLogFields()) declared.push_back({f.column.name, DocUnit(f.column.unit)});
  // the per-scenario columns, as the table writes them
  declared.push_back({"fault_<channel>", "0/1"});
  for (const char* c : {logcol::kRefPosX, logcol::kRefPosY, logcol::kRefPosZ}) declared.push_back({c, "m"});
  for (const char* c : {logcol::kRefVelX, logcol::kRefVelY, logcol::kRefVelZ}) declared.push_back({c, "m/s"});
  declared.push_back({logcol::kRefYaw, "rad"});
  declared.push_back({"res_<ch>", "-"});
  declared.push_back({"stat_<ch>", "-"});
  declared.push_back({"alarm_<ch>", "0/1/2"});
  declared.push_back({logcol::kFdiEnvelope, "0/1"});
  EXPECT_EQ(documented, declared);
}

TEST(LogSchema, ColumnsOfAScenarioWithFaultsAndACusumBank) {
  Scenario s = LoadScenario(std::string(HELISIM_SOURCE_DIR) + "/scenarios/examples/fdi.yaml");
  ASSERT_TRUE(s.fdi.enabled);
  s.fdi.monitor.detector.type = fdi::DetectorType::kCusum;  // adds the stat_ columns
  const LogSchema schema(s);
  const auto& cols = schema.columns();
  size_t base = BaseLogFields().size();
  ASSERT_GT(cols.size(), base);
  for (size_t i = 0; i < base; ++i) EXPECT_EQ(cols[i].name, BaseLogFields()[i].column.name);
  // then one label per faulty channel, in channel order
  std::vector<std::string> labels;
  for (int c : FaultyChannels(s)) labels.push_back(logcol::Fault(static_cast<sensors::Channel>(c)));
  ASSERT_FALSE(labels.empty());
  for (size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(cols[base + i].name, labels[i]);
  // then res_, stat_, alarm_ per residual channel, and fdi_envelope last
  const std::vector<std::string> residuals = fdi::ResidualChannels(s.fdi.bank, s.fdi.monitor);
  ASSERT_EQ(cols.size(), base + labels.size() + 3 * residuals.size() + 1);
  size_t i = base + labels.size();
  for (const auto& r : residuals) {
    EXPECT_EQ(cols[i++].name, logcol::Residual(r));
    EXPECT_EQ(cols[i++].name, logcol::Statistic(r));
    EXPECT_EQ(cols[i++].name, logcol::Alarm(r));
  }
  EXPECT_EQ(cols.back().name, logcol::kFdiEnvelope);
  // the same declarations as the other writers of helisim-style logs take (the replay)
  std::vector<LogColumn> fdi_cols;
  AppendFdiColumns(residuals, true, &fdi_cols);
  for (size_t j = 0; j < fdi_cols.size(); ++j) {
    EXPECT_EQ(cols[base + labels.size() + j].name, fdi_cols[j].name);
    EXPECT_EQ(cols[base + labels.size() + j].unit, fdi_cols[j].unit);
  }
}

TEST(LogSchema, EveryColumnNameIsUniqueAndEveryFieldHasAValue) {
  const Scenario s = LoadScenario(std::string(HELISIM_SOURCE_DIR) + "/scenarios/examples/fdi.yaml");
  const LogSchema schema(s);
  std::vector<std::string> names;
  for (const auto& f : schema.fields()) {
    EXPECT_NE(f.value, nullptr) << f.column.name;
    EXPECT_FALSE(f.column.unit.empty()) << f.column.name;
    EXPECT_FALSE(f.column.doc.empty()) << f.column.name;
    names.push_back(f.column.name);
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

}  // namespace
}  // namespace helisim::sim
