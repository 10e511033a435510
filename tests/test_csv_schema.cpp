// Tests of verification/simulation/csv_schema.cpp, the trajectory CSV's one table of
// columns: README's table of the columns names exactly the schema's (the users'
// documentation cannot drift from the file), a file's columns are the schema's for its
// joints, feet and bodies, unique and safe names that match() reads back, and sim::CsvWriter
// writes that header and rows of
// as many fields.  (That every field holds its Sample's value bit for bit is
// tests/test_animate.cpp's, against the Sample's own fields.)
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/core/safe_name.hpp>
#include <walker/verification/simulation/csv_schema.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;
namespace csv = walker::sim::csv;

namespace {

/// The column as README.md spells it: `<joint>`, `<leg>`, `<body>` for whose it is.
std::vector<std::string> readmeNames(const csv::Column& c) {
  switch (c.per) {
    case csv::Per::run: return {c.name()};
    case csv::Per::joint: return {c.name("<joint>")};
    case csv::Per::foot: return {c.name("<leg>")};
    case csv::Per::body: return {c.name("<body>")};
    case csv::Per::ledger: {
      std::vector<std::string> v;
      for (std::size_t k : csv::ledgerColumnTerms()) v.push_back(host::kLedgerTerms[k].name);
      return v;
    }
    case csv::Per::law: {  // every built-in law's outputs: README names each
      std::vector<std::string> v;
      for (control::LawId id : control::allLaws())
        for (const control::LawOutput& o : control::lawEntry(id).outputs) v.push_back(o.name);
      return v;
    }
  }
  return {};
}

/// The names in the first cell of each row of README's "CSV columns" table: every
/// `backticked` text, split at spaces.
std::set<std::string> readmeColumns() {
  std::ifstream in(std::string(WALKER_SOURCE_DIR) + "/README.md");
  std::string line;
  while (std::getline(in, line) && line.rfind("CSV columns (", 0) != 0) {
  }
  while (std::getline(in, line) && line != "| columns | meaning |") {
  }
  std::getline(in, line);  // |---|---|
  std::set<std::string> names;
  while (std::getline(in, line) && line.rfind("| ", 0) == 0) {
    const std::string cell = line.substr(2, line.find(" | ") - 2);
    for (std::size_t a = cell.find('`'); a != std::string::npos; a = cell.find('`', a)) {
      const std::size_t b = cell.find('`', a + 1);
      std::istringstream words(cell.substr(a + 1, b - a - 1));
      for (std::string w; words >> w;) names.insert(w);
      a = b + 1;
    }
  }
  return names;
}

/// The arachnid's entities, with the outputs of `law`.
csv::Entities arachnid(control::LawId law = control::LawId::eq36) {
  const model::WalkerModel m(model::preset("arachnid"));
  csv::Entities e;
  for (const control::LawOutput& o : control::lawEntry(law).outputs) e.law_outputs.push_back(o.name);
  for (const auto& j : m.joints()) e.joints.push_back(j.name);
  for (const auto& f : m.feet()) e.feet.push_back(f.name);
  e.bodies = sim::bodyNames(m.morphology());
  return e;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(readme_documents_exactly_the_schemas_columns) {
  const std::set<std::string> documented = readmeColumns();
  BOOST_TEST_REQUIRE(documented.size() > 20u, "README.md's CSV table not found");
  std::set<std::string> schema;
  for (const csv::Column* c : csv::kColumns)
    for (const std::string& n : readmeNames(*c)) schema.insert(n);
  for (const std::string& n : schema) BOOST_TEST(documented.count(n) == 1u, n << " is not in README.md's CSV table");
  for (const std::string& n : documented) BOOST_TEST(schema.count(n) == 1u, "README.md lists " << n << ", no column of the CSV");
}

BOOST_AUTO_TEST_CASE(the_tables_groups_are_contiguous_and_of_one_kind) {
  std::set<int> seen;
  for (std::size_t i = 0; i < csv::kColumns.size(); ++i) {
    const csv::Column& c = *csv::kColumns[i];
    BOOST_TEST_CONTEXT(c.pattern) {
      BOOST_TEST(std::string(c.unit).size() > 0);
      BOOST_TEST(std::string(c.meaning).size() > 0);
      BOOST_TEST(c.value != nullptr);
      BOOST_TEST((std::string(c.pattern).find("<>") != std::string::npos) == (c.per != csv::Per::run));
      if (i > 0 && csv::kColumns[i - 1]->group == c.group) {
        BOOST_TEST((csv::kColumns[i - 1]->per == c.per));
      } else {
        BOOST_TEST(seen.insert(c.group).second, "group " << c.group << " appears twice apart");
      }
    }
  }
  // The ledger's columns are every term but the two written as actuator_work and contact_work.
  BOOST_TEST(csv::ledgerColumnTerms().size() == host::kLedgerTerms.size() - 2);
  for (std::size_t k : csv::ledgerColumnTerms()) {
    BOOST_TEST((host::kLedgerTerms[k].member != &host::Ledger::W_act));
    BOOST_TEST((host::kLedgerTerms[k].member != &host::Ledger::W_c));
  }
}

BOOST_AUTO_TEST_CASE(a_files_columns_are_unique_safe_and_read_back) {
  const csv::Entities e = arachnid();
  const std::vector<csv::FileColumn> cols = csv::fileColumns(e);
  const std::size_t n = e.joints.size(), f = e.feet.size(), b = e.bodies.size();
  const std::size_t runs = 34, ledger = csv::ledgerColumnTerms().size();
  BOOST_TEST_REQUIRE(e.law_outputs.size() == 3u);  // (36)'s kappa, f_v, p_s
  BOOST_TEST(cols.size() == runs + 6 * n + 4 * f + 7 * b + ledger + 3);
  std::set<std::string> names;
  for (const csv::FileColumn& c : cols) {
    BOOST_TEST(names.insert(c.name).second, c.name << " twice");
    BOOST_TEST(walker::isSafeName(c.name), c.name);
    // match() gives back whose column it is.
    const auto who = c.column->match(c.name);
    BOOST_TEST_REQUIRE(who.has_value(), c.name);
    const std::string expected = c.column->per == csv::Per::joint  ? e.joints.at(c.k)
                                 : c.column->per == csv::Per::foot ? e.feet.at(c.k)
                                 : c.column->per == csv::Per::body ? e.bodies.at(c.k)
                                 : c.column->per == csv::Per::ledger ? std::string(host::kLedgerTerms.at(c.k).name)
                                 : c.column->per == csv::Per::law    ? e.law_outputs.at(c.k)
                                                                     : std::string();
    BOOST_TEST(*who == expected, c.name);
  }
  BOOST_TEST(cols.front().name == "t");
  BOOST_TEST(cols[1].name == csv::q.name(e.joints.front()));
  // Entity by entity within a group: a foot's three forces together.
  const auto at = [&](const std::string& name) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (cols[i].name == name) return i;
    return cols.size();
  };
  BOOST_TEST(at(csv::F_y.name(e.feet[0])) == at(csv::F_x.name(e.feet[0])) + 1);
  BOOST_TEST(at(csv::F_x.name(e.feet[1])) == at(csv::F_z.name(e.feet[0])) + 1);
  BOOST_TEST(at(csv::pose_qz.name(e.bodies[0])) + 1 == at(csv::pose_x.name(e.bodies[1])));
  // What is not a column's name is not matched.
  BOOST_TEST(!csv::F_z.match("F__z").has_value());
  BOOST_TEST(!csv::F_z.match("F_RR_x").has_value());
  BOOST_TEST(!csv::q.match("qd_RR_knee").has_value());
  BOOST_TEST(*csv::qd.match("qd_RR_knee") == "RR_knee");
  BOOST_TEST(!csv::t.match("tt").has_value());
}

// A law's outputs are columns of its runs only, in its order, after the ledger's; a law
// output named like another column is refused, naming it, not written as an ambiguous file.
BOOST_AUTO_TEST_CASE(law_outputs_are_the_run_laws_columns) {
  const auto names = [](const csv::Entities& e) {
    std::vector<std::string> v;
    for (const csv::FileColumn& c : csv::fileColumns(e)) v.push_back(c.name);
    return v;
  };
  const std::vector<std::string> with36 = names(arachnid(control::LawId::eq36));
  const std::vector<std::string> pd = names(arachnid(control::LawId::pd));
  BOOST_TEST(with36.size() == pd.size() + 3);
  const auto at = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) - v.begin();
  };
  BOOST_TEST(at(with36, "f_v") == at(with36, "kappa") + 1);
  BOOST_TEST(at(with36, "p_s") == at(with36, "f_v") + 1);
  BOOST_TEST(at(with36, "kappa") > at(with36, csv::energy_residual.name()));
  for (const char* n : {"kappa", "f_v", "p_s"})
    BOOST_TEST(at(pd, n) == static_cast<long>(pd.size()), n << " in a run of pd");
  for (const char* clash : {"t", "sigma", "q_RR_knee"}) {
    csv::Entities e = arachnid(control::LawId::pd);
    e.law_outputs = {"mine", clash};
    try {
      csv::fileColumns(e);
      BOOST_ERROR(clash << ": not refused");
    } catch (const std::invalid_argument& x) {
      BOOST_TEST(std::string(x.what()).find(std::string("'") + clash + "' twice") != std::string::npos, x.what());
    }
  }
}

// The writer's header is the schema's, and every row has its field count; the counts and
// flags are written as integers ("4", "1"), as the file always had them.
BOOST_AUTO_TEST_CASE(the_writer_writes_the_schemas_header_and_rows) {
  host::HostOptions ho;
  ho.law.id = control::LawId::eq22;
  ho.law.gains = control::Gains::defaults(14);
  sim::SimOptions so;
  so.duration = 0.02;
  sim::Simulation simulation(model::preset("arachnid"), ho, so);
  std::ostringstream out;
  sim::CsvWriter writer(out, simulation.model(), simulation.host().options().law.id);
  BOOST_TEST(out.str().empty());  // the header goes out with the first row
  const sim::RunResult r = simulation.run([&](const sim::Sample& s) { writer.write(s); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  std::istringstream in(out.str());
  std::string header;
  std::getline(in, header);
  std::string expected;
  for (const csv::FileColumn& c : csv::fileColumns(arachnid(control::LawId::eq22))) expected += (expected.empty() ? "" : ",") + c.name;
  BOOST_TEST(header == expected);
  const std::vector<std::string> names = split(header);
  int rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    const std::vector<std::string> fields = split(line);
    BOOST_TEST_REQUIRE(fields.size() == names.size(), "row " << rows);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == csv::feet_in_contact.name() || names[i] == csv::pss_active.name())
        BOOST_TEST(fields[i].find_first_not_of("0123456789") == std::string::npos, names[i] << " = " << fields[i]);
      else if (names[i] == csv::energy_residual.name() && rows == 0)
        BOOST_TEST(fields[i] == "0");
  }
  BOOST_TEST(rows == 3);  // t = 0, 0.01, 0.02
}
