// The self-contained viewer page (see html_view.h): geometry and metadata embedded in
// <script> elements that are data, not code, and a small hand-written WebGL 2 viewer.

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
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// JSON text safe inside a <script> element: no "</" can close it.
std::string scriptSafe(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 2)) json.replace(at, 2, "<\\/");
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

constexpr const char* kScript = R"JS(
(function () {
  'use strict';
  const body = document.body;
  const message = document.getElementById('message');
  function fail(text) {
    body.dataset.error = text;
    message.textContent = text;
    message.style.display = 'block';
  }
  window.addEventListener('error', function (e) { fail('error: ' + e.message); });
  try {
    main();
  } catch (e) {
    fail('error: ' + (e && e.message ? e.message : e));
    throw e;
  }

  function decode(id) {
    const base64 = document.getElementById(id).textContent.trim();
    if (Uint8Array.fromBase64) return Uint8Array.fromBase64(base64).buffer;
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    return bytes.buffer;
  }

  function main() {
    const meta = JSON.parse(document.getElementById('sealdec-meta').textContent);
    const positions = new Float32Array(decode('sealdec-positions'));
    const indices = new Uint32Array(decode('sealdec-indices'));
    const parts = meta.parts;
    body.dataset.decodeMs = String(Math.round(performance.now()));
    const state = { explode: meta.explode, yaw: -45, pitch: 30, zoom: 1, hidden: new Set() };

    // The side panel: slider, per-part toggles and the table.
    const slider = document.getElementById('explode');
    const sliderValue = document.getElementById('explode-value');
    const rows = document.getElementById('rows');
    const fmt = function (x) { return x === null || x === undefined ? '' : Number(x).toPrecision(4); };
    const boxes = [];
    parts.forEach(function (p, i) {
      const tr = document.createElement('tr');
      const c = 'rgb(' + p.colour.join(',') + ')';
      tr.innerHTML = '<td><input type="checkbox" checked></td><td><span class="swatch" style="background:' + c +
          '"></span>' + p.name + '</td><td>' + fmt(p.volume) + '</td><td>' + fmt(p.area) + '</td><td>' +
          fmt(p.cutArea) + '</td><td>' + p.faces + '</td>';
      const box = tr.querySelector('input');
      box.id = 'part-' + i;
      box.addEventListener('change', function () {
        if (box.checked) state.hidden.delete(i); else state.hidden.add(i);
        changed(true);
      });
      boxes.push(box);
      rows.appendChild(tr);
    });
    document.getElementById('all').addEventListener('click', function () { state.hidden.clear(); changed(true); });
    document.getElementById('none').addEventListener('click', function () {
      parts.forEach(function (p, i) { state.hidden.add(i); });
      changed(true);
    });
    slider.addEventListener('input', function () { state.explode = Number(slider.value); changed(true); });

    function readHash() {
      const h = new URLSearchParams(location.hash.replace(/^#/, ''));
      const num = function (key, lo, hi, fallback) {
        const v = Number(h.get(key));
        return h.has(key) && isFinite(v) ? Math.min(hi, Math.max(lo, v)) : fallback;
      };
      state.explode = num('explode', 0, 2, state.explode);
      state.yaw = num('yaw', -1e9, 1e9, state.yaw);
      state.pitch = num('pitch', -89, 89, state.pitch);
      state.zoom = num('zoom', 0.05, 50, state.zoom);
      if (h.has('hide')) {
        state.hidden = new Set(h.get('hide').split(',').filter(function (s) { return s !== ''; }).map(Number));
      }
    }
    function writeHash() {
      const h = 'explode=' + state.explode + '&yaw=' + Math.round(state.yaw * 10) / 10 + '&pitch=' +
          Math.round(state.pitch * 10) / 10 + '&zoom=' + Math.round(state.zoom * 1000) / 1000 +
          (state.hidden.size ? '&hide=' + Array.from(state.hidden).sort(function (a, b) { return a - b; }).join(',') : '');
      history.replaceState(null, '', '#' + h);
    }
    function syncControls() {
      slider.value = String(state.explode);
      sliderValue.textContent = state.explode.toFixed(2);
      boxes.forEach(function (box, i) { box.checked = !state.hidden.has(i); });
    }

    // WebGL 2: indexed triangles, flat normals from screen-space derivatives.
    const canvas = document.getElementById('canvas');
    const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
    if (!gl) { fail('This page needs WebGL 2, which this browser does not provide.'); return; }
    function shader(type, source) {
      const s = gl.createShader(type);
      gl.shaderSource(s, source);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('shader: ' + gl.getShaderInfoLog(s));
      return s;
    }
    const program = gl.createProgram();
    gl.attachShader(program, shader(gl.VERTEX_SHADER, '#version 300 es\n' +
        'in vec3 position; uniform mat4 modelView; uniform mat4 projection; uniform vec3 offset;\n' +
        'out vec3 viewPos;\n' +
        'void main() { vec4 p = modelView * vec4(position + offset, 1.0); viewPos = p.xyz; gl_Position = projection * p; }'));
    gl.attachShader(program, shader(gl.FRAGMENT_SHADER, '#version 300 es\nprecision highp float;\n' +
        'in vec3 viewPos; uniform vec3 colour; out vec4 fragColour;\n' +
        'void main() { vec3 n = normalize(cross(dFdx(viewPos), dFdy(viewPos)));\n' +
        '  float s = 0.32 + 0.68 * max(0.0, dot(n, normalize(vec3(-0.35, 0.55, 0.76))));\n' +
        '  fragColour = vec4(colour * s, 1.0); }'));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error('program: ' + gl.getProgramInfoLog(program));
    gl.useProgram(program);
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const vbo = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, vbo);
    gl.bufferData(gl.ARRAY_BUFFER, positions, gl.STATIC_DRAW);
    const loc = gl.getAttribLocation(program, 'position');
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
    const ibo = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
    const u = {};
    ['modelView', 'projection', 'offset', 'colour'].forEach(function (n) { u[n] = gl.getUniformLocation(program, n); });
    gl.enable(gl.DEPTH_TEST);
    gl.enable(gl.CULL_FACE);

    function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
    function crossv(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
    function dotv(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
    function unit(a) { const n = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / n, a[1] / n, a[2] / n]; }

    const centre = meta.centre;
    function draw() {
      const w = Math.max(1, Math.round(canvas.clientWidth * (window.devicePixelRatio || 1)));
      const h = Math.max(1, Math.round(canvas.clientHeight * (window.devicePixelRatio || 1)));
      if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
      gl.viewport(0, 0, w, h);
      gl.clearColor(1, 1, 1, 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      // Fit the exploded parts: the sphere around the centre holding every part.
      let radius = 1e-9;
      parts.forEach(function (p) {
        radius = Math.max(radius, (1 + state.explode) * Math.hypot.apply(null, sub(p.centroid, centre)) + p.radius);
      });
      const fov = 35 * Math.PI / 180;
      const dist = radius / Math.sin(fov / 2) / state.zoom;
      const yaw = state.yaw * Math.PI / 180, pitch = state.pitch * Math.PI / 180;
      const eye = [centre[0] + dist * Math.cos(pitch) * Math.cos(yaw), centre[1] + dist * Math.cos(pitch) * Math.sin(yaw),
                   centre[2] + dist * Math.sin(pitch)];
      const f = unit(sub(centre, eye)), s = unit(crossv(f, [0, 0, 1])), up = crossv(s, f);
      const modelView = [s[0], up[0], -f[0], 0, s[1], up[1], -f[1], 0, s[2], up[2], -f[2], 0,
                         -dotv(s, eye), -dotv(up, eye), dotv(f, eye), 1];
      const near = Math.max(dist - 1.5 * radius, dist * 1e-3), far = dist + 1.5 * radius;
      const t = 1 / Math.tan(fov / 2), aspect = w / h;
      const sx = aspect >= 1 ? t / aspect : t, sy = aspect >= 1 ? t : t * aspect;
      const projection = [sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, 2 * far * near / (near - far), 0];
      gl.uniformMatrix4fv(u.modelView, false, modelView);
      gl.uniformMatrix4fv(u.projection, false, projection);
      parts.forEach(function (p, i) {
        if (state.hidden.has(i)) return;
        const o = sub(p.centroid, centre);
        gl.uniform3f(u.offset, o[0] * state.explode, o[1] * state.explode, o[2] * state.explode);
        gl.uniform3f(u.colour, p.colour[0] / 255, p.colour[1] / 255, p.colour[2] / 255);
        gl.drawElements(gl.TRIANGLES, p.indexCount, gl.UNSIGNED_INT, p.indexOffset * 4);
      });
      const err = gl.getError();
      if (err !== gl.NO_ERROR) throw new Error('WebGL error ' + err);
    }

    let pending = false;
    function changed(updateHash) {
      syncControls();
      if (updateHash) writeHash();
      if (pending) return;
      pending = true;
      requestAnimationFrame(function () {
        pending = false;
        try { draw(); } catch (e) { fail('error: ' + e.message); throw e; }
        body.dataset.frames = String(Number(body.dataset.frames || 0) + 1);
        if (!body.dataset.ready) body.dataset.readyMs = String(Math.round(performance.now()));
        body.dataset.ready = '1';
      });
    }

    // Orbit with a drag, zoom with the wheel, reset with a double click.
    let drag = null;
    canvas.addEventListener('pointerdown', function (e) { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag) return;
      state.yaw -= (e.clientX - drag[0]) * 0.4;
      state.pitch = Math.min(89, Math.max(-89, state.pitch + (e.clientY - drag[1]) * 0.4));
      drag = [e.clientX, e.clientY];
      changed(false);
    });
    canvas.addEventListener('pointerup', function () { drag = null; writeHash(); });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      state.zoom = Math.min(50, Math.max(0.05, state.zoom * Math.exp(-e.deltaY * 0.001)));
      changed(true);
    }, { passive: false });
    canvas.addEventListener('dblclick', function () { state.yaw = -45; state.pitch = 30; state.zoom = 1; changed(true); });
    window.addEventListener('resize', function () { changed(false); });
    window.addEventListener('hashchange', function () { readHash(); changed(false); });

    readHash();
    changed(false);
  }
})();
)JS";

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
  const nlohmann::json* reportParts = report.is_object() && report.contains("parts") && report["parts"].is_array()
                                          ? &report["parts"]
                                          : nullptr;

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
    nlohmann::json entry = {{"name", htmlEscape(name)},
                            {"colour", {rgb.r, rgb.g, rgb.b}},
                            {"centroid", {c.x - origin.x, c.y - origin.y, c.z - origin.z}},
                            {"radius", radius},
                            {"indexOffset", indexBase},
                            {"indexCount", 3 * static_cast<std::size_t>(m.numFaces())},
                            {"faces", m.numFaces()},
                            {"volume", finiteOr(row ? *row : nlohmann::json(), "volume", volume)},
                            {"area", finiteOr(row ? *row : nlohmann::json(), "area", surfaceArea(m))}};
    entry["cutArea"] = row && row->contains("cut_area") && (*row)["cut_area"].is_number() ? (*row)["cut_area"] : nlohmann::json(nullptr);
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
  html += "<label class=\"slider\">explode <input type=\"range\" id=\"explode\" min=\"0\" max=\"2\" step=\"0.01\">"
          "<span id=\"explode-value\"></span></label>\n";
  html += "<table><thead><tr><th></th><th>part</th><th>volume</th><th>area</th><th>cut area</th><th>faces</th></tr>"
          "</thead><tbody id=\"rows\"></tbody></table>\n";
  html += "<div class=\"buttons\"><button id=\"all\">show all</button> <button id=\"none\">hide all</button></div>\n";
  html += "<div class=\"hint\">drag to orbit, wheel to zoom, double-click to reset</div></div>\n";
  html += "<script type=\"application/json\" id=\"sealdec-meta\">" + scriptSafe(meta.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) + "</script>\n";
  html += "<script type=\"application/octet-stream\" id=\"sealdec-positions\">" + base64(positions) + "</script>\n";
  html += "<script type=\"application/octet-stream\" id=\"sealdec-indices\">" + base64(indices) + "</script>\n";
  html += "<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return html;
}

void writeDecompositionView(const fs::path& dir, const fs::path& out, const HtmlViewOptions& options) {
  const std::vector<TriMesh> parts = readPartMeshes(dir);
  std::string report;
  std::error_code ec;
  if (fs::is_regular_file(dir / "report.json", ec)) report = readFileBytes(dir / "report.json");
  HtmlViewOptions o = options;
  if (o.title == HtmlViewOptions{}.title) o.title = "sealdec: " + fs::absolute(dir).lexically_normal().filename().string();
  writeFileBytes(out, viewerHtml(parts, report, o));
}

}  // namespace sealdec
