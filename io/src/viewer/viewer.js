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
