#include "problem_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bigha::experiments {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) out.push_back(part);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string format_state(const std::vector<double>& s) {
  std::string out;
  char buf[40];
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", s[i]);
    if (i) out += ' ';
    out += buf;
  }
  return out;
}

}  // namespace

std::vector<double> parse_state(const std::string& s, const std::string& where) {
  std::vector<double> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(v)) throw std::runtime_error(where + ": '" + tok + "' is not a finite number");
    out.push_back(v);
  }
  if (out.empty()) throw std::runtime_error(where + ": empty state");
  return out;
}

std::vector<ProblemRow> read_problem_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the problem file (make it with `bigha-experiments sample`)");
  std::vector<ProblemRow> rows;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ": line " + std::to_string(number);
    if (!header) {
      if (line != "index,map,start,goal") throw std::runtime_error(where + ": expected the header 'index,map,start,goal'");
      header = true;
      continue;
    }
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != 4) throw std::runtime_error(where + ": expected 4 comma-separated fields, got " + std::to_string(f.size()));
    ProblemRow r;
    try {
      r.index = std::stoi(f[0]);
    } catch (const std::exception&) {
      throw std::runtime_error(where + ": index '" + f[0] + "' is not an integer");
    }
    r.map = f[1];
    r.start = parse_state(f[2], where + " (start)");
    r.goal = parse_state(f[3], where + " (goal)");
    if (r.start.size() != r.goal.size()) throw std::runtime_error(where + ": start and goal differ in size");
    rows.push_back(std::move(r));
  }
  if (!header) throw std::runtime_error(path + ": no header line 'index,map,start,goal'");
  return rows;
}

void write_problem_file(const std::string& path, const std::vector<std::string>& comments,
                        const std::vector<ProblemRow>& rows) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write the problem file");
    for (const std::string& c : comments) out << "# " << c << '\n';
    out << "index,map,start,goal\n";
    for (const ProblemRow& r : rows) out << r.index << ',' << r.map << ',' << format_state(r.start) << ',' << format_state(r.goal) << '\n';
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename " + tmp);
}

}  // namespace bigha::experiments
