// The self-contained viewer page (see html_view.h): geometry and metadata embedded in
// <script> elements that are data, not code, and a small hand-written WebGL 2 viewer
// (viewer.js, embedded at build time: viewer_script.h).

#include "sealdec/html_view.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/png_io.h"
#include "sealdec/render.h"
#include "viewer/viewer_script.h"

namespace sealdec {
namespace fs = std::filesystem;

namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned(static_cast<unsigned char>(bytes[i])) << 16) |
                       (unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                       unsigned(static_cast<unsigned char>(bytes[i + 2]));
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += kDigits[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// Appends a 32-bit value little-endian, as JavaScript's typed arrays read it on every
/// platform browsers run on.
void putLe32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out += static_cast<char>((v >> (8 * k)) & 0xff);
}

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// JSON text safe inside a <script> element: no "</" can close it.
std::string scriptSafe(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 2))
    json.replace(at, 2, "<\\/");
  return json;
}

double finiteOr(const nlohmann::json& j, const char* key, double fallback) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  return fallback;
}

constexpr const char* kStyle = R"CSS(
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; background: #fff; }
body { display: flex; overflow: hidden; }
#view { flex: 1; position: relative; min-width: 0; }
#canvas { width: 100%; height: 100%; display: block; cursor: grab; touch-action: none; }
#message { display: none; position: absolute; left: 1em; top: 1em; right: 1em; padding: .8em; background: #fee; border: 1px solid #c33; }
#side { width: 430px; overflow: auto; padding: 10px 12px; border-left: 1px solid #ddd; box-sizing: border-box; }
#side h1 { font-size: 15px; margin: 0 0 8px; }
#side label.slider { display: flex; align-items: center; gap: 8px; margin: 6px 0 10px; }
#side input[type=range] { flex: 1; }
table { border-collapse: collapse; width: 100%; }
th, td { padding: 2px 4px; font-size: 12px; text-align: right; white-space: nowrap; }
th:nth-child(-n+2), td:nth-child(-n+2) { text-align: left; }
tbody tr:nth-child(odd) { background: #f5f5f5; }
.swatch { display: inline-block; width: 11px; height: 11px; vertical-align: -1px; margin-right: 4px; border: 1px solid #0003; }
.buttons { margin: 8px 0; } .hint { color: #777; margin-top: 10px; }
)CSS";

}  // namespace

std::string viewerHtml(std::span<const TriMesh> parts, const std::string& reportJson, const HtmlViewOptions& options) {
  if (parts.empty()) throw Error(ErrorCode::InvalidArgument, "no parts to show");
  nlohmann::json report;
  if (!reportJson.empty()) {
    try {
      report = nlohmann::json::parse(reportJson);
    } catch (const nlohmann::json::exception& e) {
      throw Error(ErrorCode::ParseError, std::string("report.json: ") + e.what());
    }
  }
  const nlohmann::json* reportParts =
      report.is_object() && report.contains("parts") && report["parts"].is_array() ? &report["parts"] : nullptr;

  // Positions relative to the bounding-box centre keep float precision far from the origin.
  Box box;
  for (const TriMesh& m : parts)
    for (const Vec3& p : m.points) box.extend(p);
  const Vec3 origin = box.empty() ? Vec3{} : (box.lo + box.hi) * 0.5;
  const std::vector<int> colour = partColourIndices(parts);
  const auto palette = renderPalette();

  std::string positions, indices;
  nlohmann::json metaParts = nlohmann::json::array();
  Vec3 weighted;
  double totalVolume = 0;
  Index vertexBase = 0;
  std::size_t indexBase = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const TriMesh& m = parts[p];
    for (const Vec3& q : m.points) {
      const Vec3 r = q - origin;
      for (int k = 0; k < 3; ++k) putLe32(positions, std::bit_cast<std::uint32_t>(static_cast<float>(r[k])));
    }
    for (const Triangle& t : m.faces)
      for (Index v : t) putLe32(indices, vertexBase + v);
    const Vec3 c = solidCentroid(m);
    double radius = 0;
    for (const Vec3& q : m.points) radius = std::max(radius, norm(q - c));
    const double volume = std::fabs(signedVolume(m));
    weighted += c * volume;
    totalVolume += volume;
    const Rgb rgb = palette[static_cast<std::size_t>(colour[p])];
    const nlohmann::json* row = reportParts && p < reportParts->size() ? &(*reportParts)[p] : nullptr;
    std::string name = "part " + std::to_string(p);
    if (row && row->contains("file") && (*row)["file"].is_string()) name = (*row)["file"].get<std::string>();
    // A part in a single file (--single-file) is named within it.
    if (row && row->contains("name") && (*row)["name"].is_string() &&
        name.rfind((*row)["name"].get<std::string>(), 0) != 0)
      name.append(":").append((*row)["name"].get<std::string>());
    nlohmann::json entry = {{"name", htmlEscape(name)},
                            {"colour", {rgb.r, rgb.g, rgb.b}},
                            {"centroid", {c.x - origin.x, c.y - origin.y, c.z - origin.z}},
                            {"radius", radius},
                            {"indexOffset", indexBase},
                            {"indexCount", 3 * static_cast<std::size_t>(m.numFaces())},
                            {"faces", m.numFaces()},
                            {"volume", finiteOr(row ? *row : nlohmann::json(), "volume", volume)},
                            {"area", finiteOr(row ? *row : nlohmann::json(), "area", surfaceArea(m))}};
    entry["cutArea"] = row && row->contains("cut_area") && (*row)["cut_area"].is_number() ? (*row)["cut_area"]
                                                                                          : nlohmann::json(nullptr);
    metaParts.push_back(entry);
    vertexBase += m.numVertices();
    indexBase += 3 * static_cast<std::size_t>(m.numFaces());
  }
  // The parts move away from their volume-weighted centroid: the input's, as they fill it.
  const Vec3 centre = totalVolume > 0 ? weighted / totalVolume - origin : Vec3{};
  const nlohmann::json meta = {{"title", options.title},
                               {"explode", std::clamp(options.explode, 0.0, 2.0)},
                               {"centre", {centre.x, centre.y, centre.z}},
                               {"parts", metaParts}};

  std::string html;
  html.reserve(positions.size() * 4 / 3 + indices.size() * 4 / 3 + 20000);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // How `sealdec view` tells its own page, which it may replace, from a user's file.
  html += "<meta name=\"generator\" content=\"sealdec\">\n";
  html += "<title>" + htmlEscape(options.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  html += "<div id=\"view\"><canvas id=\"canvas\"></canvas><div id=\"message\"></div></div>\n";
  html += "<div id=\"side\"><h1>" + htmlEscape(options.title) + "</h1>\n";
  html += "<div>" + std::to_string(parts.size()) + (parts.size() == 1 ? " part" : " parts") + "</div>\n";
  html +=
      "<label class=\"slider\">explode <input type=\"range\" id=\"explode\" min=\"0\" max=\"2\" step=\"0.01\">"
      "<span id=\"explode-value\"></span></label>\n";
  html +=
      "<table><thead><tr><th></th><th>part</th><th>volume</th><th>area</th><th>cut area</th><th>faces</th></tr>"
      "</thead><tbody id=\"rows\"></tbody></table>\n";
  html += "<div class=\"buttons\"><button id=\"all\">show all</button> <button id=\"none\">hide all</button></div>\n";
  html += "<div class=\"hint\">drag to orbit, wheel to zoom, double-click to reset</div></div>\n";
  html += "<script type=\"application/json\" id=\"sealdec-meta\">" +
          scriptSafe(meta.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) + "</script>\n";
  html += "<script type=\"application/octet-stream\" id=\"sealdec-positions\">" + base64(positions) + "</script>\n";
  html += "<script type=\"application/octet-stream\" id=\"sealdec-indices\">" + base64(indices) + "</script>\n";
  html += "<script>" + std::string(detail::kViewerScript) + "</script>\n</body>\n</html>\n";
  return html;
}

void writeDecompositionView(const fs::path& dir, const fs::path& out, const HtmlViewOptions& options) {
  const std::vector<TriMesh> parts = readPartMeshes(dir);
  std::string report;
  std::error_code ec;
  if (fs::is_regular_file(dir / "report.json", ec)) report = readFileBytes(dir / "report.json");
  HtmlViewOptions o = options;
  if (o.title == HtmlViewOptions{}.title)
    o.title = "sealdec: " + fs::absolute(dir).lexically_normal().filename().string();
  writeFileBytes(out, viewerHtml(parts, report, o));
}

}  // namespace sealdec
