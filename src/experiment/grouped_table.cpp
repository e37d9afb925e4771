#include "experiment/grouped_table.h"

#include <fmt/core.h>

namespace nctd::experiment {

std::string latex_escape(const std::string& text) {
  std::string out;
  for (char c : text) switch (c) {
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '{':
      case '}':
      case '$':
      case '&':
      case '#':
      case '_':
      case '%':
        out += '\\';
        out += c;
        break;
      default:
        out += c;
    }
  return out;
}

std::string grouped_markdown(const GroupedTable& t) {
  std::string head = "|", rule = "|";
  for (const TableColumn& s : t.stub) {
    head += " " + s.markdown + " |";
    rule += "---|";
  }
  for (const std::string& g : t.groups)
    for (const TableColumn& c : t.columns) {
      head += " " + g + " " + c.markdown + " |";
      rule += "---|";
    }
  std::string s = head + "\n" + rule + "\n";
  for (const std::vector<GroupedTable::Row>& block : t.blocks)
    for (size_t r = 0; r < block.size(); ++r) {
      std::string line = "|";
      for (size_t k = 0; k < block[r].stub.size(); ++k)
        line += " " + (k == 0 && r > 0 ? std::string() : block[r].stub[k]) + " |";
      for (const std::string& cell : block[r].cells) line += " " + cell + " |";
      s += line + "\n";
    }
  return s;
}

std::string grouped_latex(const GroupedTable& t) {
  const size_t stubs = t.stub.size(), width = t.columns.size();
  std::string spec;
  for (size_t k = 0; k < stubs; ++k) spec += (k == 0 ? "c|" : "l|");
  for (size_t g = 0; g < t.groups.size(); ++g) {
    spec += std::string(width, 'c');
    if (g + 1 < t.groups.size()) spec += "|";
  }
  const size_t total = stubs + t.groups.size() * width;
  std::string s = "% needs \\usepackage{multirow}\n\\begin{tabular}{" + spec + "}\n\\hline\n";
  // Heading row 1: the stub headings span both rows; each group's name spans its columns.
  std::string row;
  for (size_t k = 0; k < stubs; ++k)
    row += (k ? " & " : "") + fmt::format("\\multirow{{2}}{{*}}{{{}}}", t.stub[k].latex);
  for (size_t g = 0; g < t.groups.size(); ++g)
    row += fmt::format(" & \\multicolumn{{{}}}{{c{}}}{{{}}}", width, g + 1 < t.groups.size() ? "|" : "",
                       latex_escape(t.groups[g]));
  s += row + fmt::format(" \\\\ \\cline{{{}-{}}}\n", stubs + 1, total);
  row.clear();
  for (size_t k = 0; k < stubs; ++k) row += k ? " &" : "";
  for (size_t g = 0; g < t.groups.size(); ++g)
    for (const TableColumn& c : t.columns) row += (row.empty() && stubs == 0 ? "" : " & ") + c.latex;
  s += row + " \\\\\n\\hline\n";
  for (size_t b = 0; b < t.blocks.size(); ++b) {
    const std::vector<GroupedTable::Row>& block = t.blocks[b];
    for (size_t r = 0; r < block.size(); ++r) {
      row.clear();
      for (size_t k = 0; k < block[r].stub.size(); ++k) {
        std::string cell;
        if (k > 0)
          cell = latex_escape(block[r].stub[k]);
        else if (r == 0)
          cell = block.size() > 1
                     ? fmt::format("\\multirow{{{}}}{{*}}{{{}}}", block.size(), latex_escape(block[r].stub[0]))
                     : latex_escape(block[r].stub[0]);
        row += (k ? " & " : "") + cell;
      }
      for (const std::string& cell : block[r].cells) row += " & " + latex_escape(cell);
      s += row + " \\\\\n";
    }
    s += b + 1 < t.blocks.size() && t.double_rule_between_blocks ? "\\hline\\hline\n" : "\\hline\n";
  }
  return s + "\\end{tabular}\n";
}

}  // namespace nctd::experiment
