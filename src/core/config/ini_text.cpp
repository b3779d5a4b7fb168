// INI text to raw entries through inih, feeding it line by line so every key keeps its line.
#include "core/config/raw.hpp"
#include "core/error.hpp"

#include <cstring>
#include <ini.h>
#include <map>
#include <string_view>

namespace pstac::config {

namespace {

// Debian's inih is built without INI_HANDLER_LINENO and always reports the section as written
// (truncated to 50 characters), so the reader below tracks the line and the current section.
constexpr int max_line = 65536;

struct ParseState {
  std::string_view text;
  std::size_t pos = 0;
  int line = 0; // line most recently handed to inih
  std::string file;
  std::string section;
  RawDocument doc;
  std::vector<std::string> lines; // for syntax-error messages
  std::string error;              // first problem found inside the callbacks
  // Where each key first appeared in this file: one file sets each key once (a section may be
  // opened again; an including file may still override an included one).
  std::map<std::pair<std::string, std::string>, int> key_line;
};

void fail(ParseState& st, const std::string& message) {
  if (st.error.empty()) st.error = st.file + ":" + std::to_string(st.line) + ": " + message;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

// Notes a "[name]" header so that sections without keys are still seen.
void note_header(ParseState& st, std::string_view line) {
  line = trim(line);
  if (st.line == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line = trim(line.substr(3));
  if (line.empty() || line.front() != '[') return;
  const auto close = line.find(']');
  if (close == std::string_view::npos) return; // inih reports the syntax error
  st.section = std::string(trim(line.substr(1, close - 1)));
  st.doc.sections.push_back({st.section, {st.file, st.line}});
}

// fgets-style reader handing inih one whole line per call.
char* read_line(char* buffer, int size, void* stream) {
  auto& st = *static_cast<ParseState*>(stream);
  if (st.pos >= st.text.size()) return nullptr;
  std::size_t end = st.text.find('\n', st.pos);
  end = end == std::string_view::npos ? st.text.size() : end + 1;
  std::size_t n = end - st.pos;
  ++st.line;
  const std::string_view line = st.text.substr(st.pos, n);
  st.lines.emplace_back(trim(line));
  if (n + 1 > static_cast<std::size_t>(size)) {
    fail(st, "line is too long");
    n = static_cast<std::size_t>(size) - 1;
  }
  // inih reads C strings: a NUL byte would silently cut the line there.
  if (line.find('\0') != std::string_view::npos) fail(st, "the line holds a NUL byte");
  std::memcpy(buffer, line.data(), n);
  buffer[n] = '\0';
  st.pos = end;
  note_header(st, line);
  return buffer;
}

int on_key(void* user, const char* /*section*/, const char* name, const char* value) {
  auto& st = *static_cast<ParseState*>(user);
  const std::string key(trim(name));
  if (key.empty()) fail(st, "missing key name before '='");
  if (const auto [it, fresh] = st.key_line.emplace(std::pair{st.section, key}, st.line);
      !fresh && key != "include")
    fail(st, "[" + st.section + "] " + key + " is set twice in this file (first at line " +
                 std::to_string(it->second) + "): which one is meant?");
  std::string_view v = trim(value);
  // inih keeps "key =   # note" as "# note"; a value that starts a comment is empty.
  if (!v.empty() && (v.front() == '#' || v.front() == ';')) v = {};
  st.doc.entries.push_back({st.section, key, std::string(v), {st.file, st.line}});
  return 1;
}

// Sets inih's run-time options for one parse and restores them afterwards.
class InihOptions {
public:
  InihOptions()
      : multiline_(ini_allow_multiline), inline_(ini_inline_comment_prefixes),
        stack_(ini_use_stack), max_(ini_max_line), initial_(ini_initial_alloc) {
    static char prefixes[] = ";#";
    ini_allow_multiline = false; // an indented line is its own key, not a continuation
    ini_inline_comment_prefixes = prefixes;
    ini_use_stack = false; // the stack buffer would cap lines at 200 characters
    ini_max_line = max_line;
    ini_initial_alloc = max_line;
  }
  ~InihOptions() {
    ini_allow_multiline = multiline_;
    ini_inline_comment_prefixes = inline_;
    ini_use_stack = stack_;
    ini_max_line = max_;
    ini_initial_alloc = initial_;
  }
  InihOptions(const InihOptions&) = delete;
  InihOptions& operator=(const InihOptions&) = delete;

private:
  bool multiline_;
  char* inline_;
  bool stack_;
  int max_;
  int initial_;
};

} // namespace

RawDocument parse_ini_text(const std::string& text, const std::string& file) {
  ParseState st;
  st.text = text;
  st.file = file;
  int rc = 0;
  {
    InihOptions options;
    rc = ini_parse_stream(read_line, &st, on_key, &st);
  }
  if (!st.error.empty()) throw InputError(st.error);
  if (rc > 0) {
    const std::string& line = st.lines.at(static_cast<std::size_t>(rc - 1));
    throw InputError(file + ":" + std::to_string(rc) + ": cannot parse '" + line +
                     "': expected [section], key = value or a # comment");
  }
  if (rc != 0) throw InputError(file + ": cannot parse (inih error " + std::to_string(rc) + ")");
  return std::move(st.doc);
}

} // namespace pstac::config
