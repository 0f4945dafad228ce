// The "files" application (applications.h; thesis §6.5.2, Fig. 6.5 a/b: the file browser that
// blurs files by age): a directory listing as CSV drawn as a list view, one object per file (an
// icon box coloured by the file's type and its name), relevance by the file's age. Fields:
//   "listing": file.csv       columns name, size (bytes), modified (ISO 8601 date or date-time:
//                             2024-05-01, 2024-05-01T14:03:27, with optional seconds fraction and a
//                             Z or ±hh:mm offset; a date alone is its midnight UTC) and optionally
//                             type ("directory", "text", "image", "archive", "code", "other";
//                             default: from the name's extension, "directory" for a trailing '/')
//   "relevance": "age" | "today"
//       "age"    continuous: r = 1 for the newest file, 0 for the oldest, linear in the age
//                ("age_scale": "linear", default) or in log(1 + age / 1 minute) ("log")
//       "today"  binary: r = 1 for the files modified on the day of "now", else 0
//   "now": ISO 8601            the reference time (default: the newest file's time); its calendar
//                              day, in its own offset, is "today"
//   "row_height": px           (default 22); the rows fill columns left to right
// Every row must have a readable "modified": an empty or unreadable one is an InputError naming
// the listing, the line and the column.
#include "core/error.h"
#include "core/text.h"
#include "datasets/readers.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/app_inputs.h"
#include "reference/sdof/applications.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace fcv::sdof {

namespace files_detail {

constexpr double kSecondsPerDay = 86400, kLogAgeUnit = 60;  // log ages in minutes
constexpr double kDefaultRowHeight = 22, kMinRowHeight = 8, kMaxRowHeight = 256;
constexpr double kMargin = 12, kColumnGap = 16;
constexpr double kIconFraction = 0.72, kFontFraction = 0.6;  // of the row height
constexpr draw::Rgba kPaper{1.0f, 1.0f, 1.0f, 1.0f}, kInk{0.08f, 0.08f, 0.1f, 1.0f};

// ---- ISO 8601 -----------------------------------------------------------------------------
// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + long(doe) - 719468;
}

struct Instant {
  double seconds = 0;      // since 1970-01-01T00:00:00Z
  double day_start = 0;    // the instant's calendar day's midnight, in its own offset, in UTC seconds
};

// YYYY-MM-DD[(T| )hh:mm[:ss[.fff]]][Z|±hh:mm|±hhmm]; std::nullopt if anything is off.
std::optional<Instant> parse_iso8601(const std::string& text) {
  const std::string s = trim(text);
  std::size_t i = 0;
  auto digits = [&](int n) -> std::optional<int> {
    if (i + std::size_t(n) > s.size()) return std::nullopt;
    int v = 0;
    for (int k = 0; k < n; ++k) {
      const char c = s[i + std::size_t(k)];
      if (c < '0' || c > '9') return std::nullopt;
      v = v * 10 + (c - '0');
    }
    i += std::size_t(n);
    return v;
  };
  auto expect = [&](char c) { return i < s.size() && s[i] == c ? (++i, true) : false; };
  const auto y = digits(4);
  if (!y || !expect('-')) return std::nullopt;
  const auto mo = digits(2);
  if (!mo || !expect('-')) return std::nullopt;
  const auto d = digits(2);
  if (!d || *mo < 1 || *mo > 12 || *d < 1) return std::nullopt;
  const bool leap = (*y % 4 == 0 && *y % 100 != 0) || *y % 400 == 0;
  constexpr int kMonthDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (*d > kMonthDays[*mo - 1] + (*mo == 2 && leap)) return std::nullopt;
  double seconds_of_day = 0, offset = 0;
  if (i < s.size() && (s[i] == 'T' || s[i] == ' ')) {
    ++i;
    const auto hh = digits(2);
    if (!hh || !expect(':')) return std::nullopt;
    const auto mm = digits(2);
    if (!mm || *hh > 23 || *mm > 59) return std::nullopt;
    double ss = 0;
    if (expect(':')) {
      const auto sec = digits(2);
      if (!sec || *sec > 60) return std::nullopt;  // 60: a leap second
      ss = *sec;
      if (expect('.') || expect(',')) {
        double scale = 0.1;
        const std::size_t start = i;
        while (i < s.size() && s[i] >= '0' && s[i] <= '9') ss += scale * (s[i++] - '0'), scale *= 0.1;
        if (i == start) return std::nullopt;
      }
    }
    seconds_of_day = *hh * 3600.0 + *mm * 60.0 + ss;
    if (expect('Z')) {
    } else if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
      const double sign = s[i++] == '+' ? 1 : -1;
      const auto oh = digits(2);
      if (!oh) return std::nullopt;
      expect(':');
      const auto om = digits(2);
      if (!om || *oh > 23 || *om > 59) return std::nullopt;
      offset = sign * (*oh * 3600.0 + *om * 60.0);
    }
  }
  if (i != s.size()) return std::nullopt;
  const double midnight_local = double(days_from_civil(*y, unsigned(*mo), unsigned(*d))) * kSecondsPerDay;
  return Instant{midnight_local + seconds_of_day - offset, midnight_local - offset};
}

// ---- the listing ----------------------------------------------------------------------------
struct Entry {
  std::string name, type;
  double size = 0;
  Instant modified;
};

// The type a file browser would show for a name: by its extension, a compressed document
// ("changelog.Debian.gz", "NEWS.md.gz") by what it holds, and Debian's extension-less
// documents (copyright, README, NEWS, changelog) as text.
std::string type_of_name(const std::string& name) {
  if (!name.empty() && name.back() == '/') return "directory";
  const std::string base = lower(name.substr(name.find_last_of('/') == std::string::npos ? 0 : name.find_last_of('/') + 1));
  auto extension = [](const std::string& n) { const auto dot = n.find_last_of('.'); return dot == std::string::npos ? std::string() : n.substr(dot + 1); };
  const std::string ext = extension(base);
  auto one_of = [](const std::string& e, std::initializer_list<const char*> list) {
    return std::any_of(list.begin(), list.end(), [&](const char* x) { return e == x; });
  };
  const auto is_document = [&](const std::string& n) {
    for (const char* doc : {"copyright", "readme", "news", "changelog", "authors", "todo", "thanks"})
      if (n.rfind(doc, 0) == 0) return true;
    return one_of(extension(n), {"txt", "md", "rst", "html", "pdf", "doc", "log", "csv", "json", "xml", "properties"});
  };
  if (one_of(ext, {"gz", "xz", "bz2", "zst"}) && is_document(base.substr(0, base.size() - ext.size() - 1))) return "text";
  if (is_document(base)) return "text";
  if (one_of(ext, {"png", "jpg", "jpeg", "gif", "svg", "tif", "tiff", "exr", "webp"})) return "image";
  if (one_of(ext, {"gz", "xz", "bz2", "zip", "tar", "tgz", "zst", "deb"})) return "archive";
  if (one_of(ext, {"c", "h", "cpp", "hpp", "py", "sh", "js", "rs", "go", "java"})) return "code";
  return "other";
}

draw::Rgba type_colour(const std::string& type) {
  if (type == "directory") return {0.95f, 0.76f, 0.25f, 1.0f};
  if (type == "text") return {0.55f, 0.68f, 0.85f, 1.0f};
  if (type == "image") return {0.45f, 0.75f, 0.45f, 1.0f};
  if (type == "archive") return {0.72f, 0.5f, 0.35f, 1.0f};
  if (type == "code") return {0.65f, 0.5f, 0.8f, 1.0f};
  return {0.6f, 0.6f, 0.6f, 1.0f};
}

std::vector<Entry> read_listing(const std::filesystem::path& path) {
  const Table t = read_csv(path, {"size"});
  auto column = [&](const std::string& name, bool required) -> const Column* {
    const Column* c = t.find(name);
    if (!c && required) fail_input(path.string(), "no column \"" + name + "\" (expected name, size, modified and optionally type)");
    return c;
  };
  const Column* name = column("name", true);
  const Column* size = column("size", true);
  const Column* modified = column("modified", true);
  const Column* type = column("type", false);
  if (modified->numeric) fail_input(path.string(), "column \"modified\": expected ISO 8601 dates, got numbers");
  if (t.rows() == 0) fail_input(path.string(), "no rows");
  std::vector<Entry> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string line = "line " + std::to_string(r + 2);  // the header is line 1
    Entry e;
    e.name = name->numeric ? std::to_string(name->values[r]) : name->text[r];
    e.size = size->values[r];
    const std::string& when = modified->text[r];
    if (trim(when).empty()) fail_input(path.string(), line + ": column \"modified\": no date (expected ISO 8601, e.g. 2024-05-01T14:03:27)");
    const auto instant = parse_iso8601(when);
    if (!instant)
      fail_input(path.string(), line + ": column \"modified\": expected ISO 8601 (e.g. 2024-05-01T14:03:27Z), got \"" + when + "\"");
    e.modified = *instant;
    e.type = type && !type->numeric && !trim(type->text[r]).empty() ? trim(type->text[r]) : type_of_name(e.name);
    out.push_back(std::move(e));
  }
  return out;
}

// The name shortened with an ellipsis until it fits `width` pixels.
std::string fitted_name(const std::string& name, int font_size, double width) {
  if (text_extent(name, font_size)[0] <= width) return name;
  std::string s = name;
  while (!s.empty()) {
    do s.pop_back();
    while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80);  // whole UTF-8 characters
    if (!s.empty()) s.pop_back();
    const std::string candidate = s + "\u2026";
    if (text_extent(candidate, font_size)[0] <= width) return candidate;
  }
  return "\u2026";
}

Frame build_files(const Scene& scene, int /*threads*/) {
  const JsonFields f = scene.fields();
  const std::vector<Entry> entries = read_listing(input_file(scene, f, "listing"));
  const std::string mode = f.choice("relevance", {"age", "today"}, "age");
  const bool log_scale = f.choice("age_scale", {"linear", "log"}, "linear") == "log";
  const double row_height = f.number("row_height", kDefaultRowHeight, kMinRowHeight, kMaxRowHeight);
  Instant now = entries.front().modified;
  for (const auto& e : entries)
    if (e.modified.seconds > now.seconds) now = e.modified;
  if (f.has("now")) {
    const std::string text = f.string("now");
    const auto parsed = parse_iso8601(text);
    if (!parsed) f.fail("now", "expected an ISO 8601 date or date-time, got \"" + text + "\"");
    now = *parsed;
  }

  // relevance: r = 1 - (A(age) - A_min) / (A_max - A_min), A the age or log(1 + age / minute)
  std::vector<double> relevance;
  if (mode == "today") {
    for (const auto& e : entries)
      relevance.push_back(e.modified.seconds >= now.day_start && e.modified.seconds < now.day_start + kSecondsPerDay ? 1.0 : 0.0);
  } else {
    std::vector<double> a;
    for (const auto& e : entries) {
      const double age = std::max(0.0, now.seconds - e.modified.seconds);
      a.push_back(log_scale ? std::log1p(age / kLogAgeUnit) : age);
    }
    const double lo = *std::min_element(a.begin(), a.end()), hi = *std::max_element(a.begin(), a.end());
    for (double v : a) relevance.push_back(hi > lo ? 1.0 - (v - lo) / (hi - lo) : 1.0);
  }

  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  const int rows_per_column = std::max(1, int((frame.height - 2 * kMargin) / row_height));
  const int columns = (int(entries.size()) + rows_per_column - 1) / rows_per_column;
  const double column_width = (frame.width - 2 * kMargin - (columns - 1) * kColumnGap) / columns;
  const double icon = kIconFraction * row_height;
  const int font_size = std::max(1, int(kFontFraction * row_height));
  if (column_width < 2 * row_height) f.fail("image", "too small for " + std::to_string(entries.size()) + " rows of height " + std::to_string(row_height));
  frame.objects.push_back(draw::background_object(frame.width, frame.height, kPaper));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double x = kMargin + double(int(i) / rows_per_column) * (column_width + kColumnGap);
    const double y = kMargin + double(int(i) % rows_per_column) * row_height;
    const double icon_x = x, icon_y = y + 0.5 * (row_height - icon);
    const TextLayer text = render_text_layer(fitted_name(e.name, font_size, column_width - 1.5 * row_height), font_size, kInk);
    const int pen_x = int(std::lround(x + 1.4 * row_height)), pen_y = int(std::lround(y + 0.5 * row_height + 0.35 * font_size));
    const draw::PixelBox icon_box = draw::pixel_box(icon_x, icon_y, icon_x + icon, icon_y + icon, frame.width, frame.height);
    draw::Layer layer(draw::united(icon_box, draw::text_box(text, pen_x, pen_y, frame.width, frame.height)));
    draw::Mask m(layer.box);
    draw::cover_convex(m, draw2d::box(icon_x, icon_y, icon_x + icon, icon_y + icon));
    draw::paint(layer, m, type_colour(e.type));
    draw::paint_text(layer, text, pen_x, pen_y);
    frame.objects.push_back(draw::make_object(e.name, relevance[i], std::move(layer)));
  }
  return frame;
}

}  // namespace files_detail

FCV_SDOF_APPLICATION(files, "files", files_detail::build_files);

}  // namespace fcv::sdof
