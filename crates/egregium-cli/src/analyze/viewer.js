// egregium report viewer: plain WebGL 1, no library. Reads the mesh from the JSON block
// #mesh-data (base64 of little-endian arrays, see analyze/viewer.rs), draws it with the
// renderer's lighting (ambient + two Lambert lights + a soft specular, two-sided) and
// colours it by the selected field through the renderer's own 256-colour tables.
// Drag rotates, the wheel zooms, a double-click resets the view.
(function () {
  "use strict";
  var status = document.getElementById("viewer-status");
  var canvas = document.getElementById("view");
  var select = document.getElementById("field");
  var legend = document.getElementById("legend");

  function say(text) {
    status.textContent = text;
    status.hidden = false;
  }

  function bytes(b64) {
    var s = atob(b64);
    var out = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }
  function u16(b64) {
    var b = bytes(b64);
    var v = new DataView(b.buffer);
    var out = new Uint16Array(b.length >> 1);
    for (var i = 0; i < out.length; i++) out[i] = v.getUint16(2 * i, true);
    return out;
  }
  function u32(b64) {
    var b = bytes(b64);
    var v = new DataView(b.buffer);
    var out = new Uint32Array(b.length >> 2);
    for (var i = 0; i < out.length; i++) out[i] = v.getUint32(4 * i, true);
    return out;
  }

  var data = JSON.parse(document.getElementById("mesh-data").textContent);
  window.egregiumViewer = { ready: false };
  if (!data) return; // the page says why (a note beside the canvas)

  var gl = canvas.getContext("webgl", { preserveDrawingBuffer: true, antialias: true });
  if (!gl) {
    say("This browser gives no WebGL context: the 3D viewer cannot run; the pictures below show the mesh.");
    return;
  }

  // Mesh: positions centred on the bounding box, in units of its half diagonal.
  var q = u16(data.positions);
  var tris = u32(data.triangles);
  var nv = q.length / 3;
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  var used = new Uint8Array(nv);
  for (var i = 0; i < tris.length; i++) used[tris[i]] = 1;
  for (var v = 0; v < nv; v++) {
    if (!used[v]) continue;
    for (var k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], q[3 * v + k]);
      hi[k] = Math.max(hi[k], q[3 * v + k]);
    }
  }
  var mid = [0, 1, 2].map(function (k) { return 0.5 * (lo[k] + hi[k]); });
  var half = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  var pos = new Float32Array(3 * nv);
  for (var j = 0; j < 3 * nv; j++) pos[j] = (q[j] - mid[j % 3]) / half;

  // Area-weighted vertex normals (the renderer's smooth shading).
  var nrm = new Float32Array(3 * nv);
  for (var t = 0; t < tris.length; t += 3) {
    var a = 3 * tris[t], b = 3 * tris[t + 1], c = 3 * tris[t + 2];
    var ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
    var wx = pos[c] - pos[a], wy = pos[c + 1] - pos[a + 1], wz = pos[c + 2] - pos[a + 2];
    var nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    [a, b, c].forEach(function (o) { nrm[o] += nx; nrm[o + 1] += ny; nrm[o + 2] += nz; });
  }

  var indexType = gl.UNSIGNED_INT;
  var indices = tris;
  if (!gl.getExtension("OES_element_index_uint")) {
    if (nv > 65535) {
      say("This browser's WebGL cannot index over 65535 vertices: the 3D viewer cannot show this mesh.");
      return;
    }
    indexType = gl.UNSIGNED_SHORT;
    indices = new Uint16Array(tris);
  }

  var VS = [
    "attribute vec3 p; attribute vec3 n; attribute float t; attribute float nan;",
    "uniform mat3 R; uniform vec2 S;",
    "varying vec3 vn; varying float vt; varying float vnan;",
    "void main() {",
    "  vec3 e = R * p; vn = R * n; vt = t; vnan = nan;",
    "  gl_Position = vec4(e.x * S.x, e.y * S.y, -e.z * 0.5, 1.0);",
    "}"
  ].join("\n");
  var FS = [
    "precision highp float;",
    "uniform sampler2D lut; uniform float useField;",
    "varying vec3 vn; varying float vt; varying float vnan;",
    // The renderer's lights (egregium-render shade.rs), in view space, +z to the viewer.
    "const vec3 KEY = vec3(-0.42426407, 0.5656854, 0.70710678);",
    "const vec3 FILL = vec3(0.5883484, -0.19611614, 0.7844645);",
    "const vec3 HALF = vec3(-0.22961006, 0.30614675, 0.9238795);",
    "void main() {",
    "  vec3 base = vec3(196.0, 204.0, 218.0) / 255.0;",
    "  if (useField > 0.5) {",
    "    if (vnan > 1e-4) { base = vec3(150.0 / 255.0); }",
    "    else {",
    "      float i = floor(clamp(vt, 0.0, 1.0) * 255.0 + 0.5);",
    "      base = texture2D(lut, vec2((i + 0.5) / 256.0, 0.5)).rgb;",
    "    }",
    "  }",
    "  vec3 n = normalize(vn); if (!gl_FrontFacing) n = -n;",
    "  float d = 0.24 + 0.66 * max(dot(n, KEY), 0.0) + 0.18 * max(dot(n, FILL), 0.0);",
    "  float s = 0.16 * pow(max(dot(n, HALF), 0.0), 32.0);",
    "  gl_FragColor = vec4(min(base * d + s, 1.0), 1.0);",
    "}"
  ].join("\n");

  function shader(type, src) {
    var s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }
  var prog = gl.createProgram();
  gl.attachShader(prog, shader(gl.VERTEX_SHADER, VS));
  gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, FS));
  gl.linkProgram(prog);
  if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
  gl.useProgram(prog);

  function attribute(name, array, size) {
    var buf = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buf);
    gl.bufferData(gl.ARRAY_BUFFER, array, gl.STATIC_DRAW);
    var loc = gl.getAttribLocation(prog, name);
    gl.enableVertexAttribArray(loc);
    gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
    return buf;
  }
  attribute("p", pos, 3);
  attribute("n", nrm, 3);
  var tBuf = attribute("t", new Float32Array(nv), 1);
  var nanBuf = attribute("nan", new Float32Array(nv), 1);
  var ibuf = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibuf);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);

  var lut = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, lut);
  [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER].forEach(function (f) {
    gl.texParameteri(gl.TEXTURE_2D, f, gl.NEAREST);
  });
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);

  var uR = gl.getUniformLocation(prog, "R");
  var uS = gl.getUniformLocation(prog, "S");
  var uUse = gl.getUniformLocation(prog, "useField");
  gl.uniform1i(gl.getUniformLocation(prog, "lut"), 0);
  gl.enable(gl.DEPTH_TEST);
  gl.clearColor(1, 1, 1, 1);

  // Fields: t decoded from [-0.5, 1.5] (clamped per fragment, after interpolation, as the
  // renderer clamps after interpolating the value); 65535 means no value.
  var fields = {};
  (data.fields || []).forEach(function (f) { fields[f.key] = f; });
  function decode(f) {
    if (f.t) return;
    var raw = u16(f.values);
    f.t = new Float32Array(nv);
    f.nan = new Float32Array(nv);
    for (var i = 0; i < nv; i++) {
      if (raw[i] === 65535) f.nan[i] = 1;
      else f.t[i] = (raw[i] / 65534) * 2 - 0.5;
    }
    f.table = bytes(f.lut);
  }
  function fmt(x) { return Math.abs(x) >= 1e4 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(3) : x.toPrecision(4); }
  function showLegend(f) {
    legend.textContent = "";
    if (!f) return;
    var bar = document.createElement("canvas");
    bar.width = 256; bar.height = 12; bar.className = "bar";
    var c2 = bar.getContext("2d");
    var img = c2.createImageData(256, 12);
    for (var y = 0; y < 12; y++) for (var x = 0; x < 256; x++) {
      var o = 4 * (y * 256 + x);
      img.data[o] = f.table[3 * x]; img.data[o + 1] = f.table[3 * x + 1];
      img.data[o + 2] = f.table[3 * x + 2]; img.data[o + 3] = 255;
    }
    c2.putImageData(img, 0, 0);
    var lo = document.createElement("span"), hi = document.createElement("span");
    lo.textContent = f.range ? fmt(f.range[0]) : "no value";
    hi.textContent = f.range ? fmt(f.range[1]) : "";
    legend.appendChild(lo); legend.appendChild(bar); legend.appendChild(hi);
  }
  function setField(key) {
    var f = fields[key];
    if (f) {
      decode(f);
      gl.bindBuffer(gl.ARRAY_BUFFER, tBuf);
      gl.bufferData(gl.ARRAY_BUFFER, f.t, gl.STATIC_DRAW);
      gl.bindBuffer(gl.ARRAY_BUFFER, nanBuf);
      gl.bufferData(gl.ARRAY_BUFFER, f.nan, gl.STATIC_DRAW);
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, lut);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, 256, 1, 0, gl.RGB, gl.UNSIGNED_BYTE, f.table);
    }
    gl.uniform1f(uUse, f ? 1 : 0);
    showLegend(f);
    draw();
  }

  // View: azimuth about +y, then elevation; the renderer's iso view to start with.
  var ISO = { az: 45, el: Math.atan(Math.sqrt(0.5)) * 180 / Math.PI, zoom: 1 };
  var view = { az: ISO.az, el: ISO.el, zoom: ISO.zoom };
  function rotation() {
    var a = -view.az * Math.PI / 180, e = view.el * Math.PI / 180;
    var ca = Math.cos(a), sa = Math.sin(a), ce = Math.cos(e), se = Math.sin(e);
    // Rx(e) · Ry(a), column-major for WebGL.
    return new Float32Array([ca, se * sa, -ce * sa, 0, ce, se, sa, -se * ca, ce * ca]);
  }
  function draw() {
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    var aspect = canvas.width / canvas.height;
    var s = 0.95 * view.zoom;
    gl.uniformMatrix3fv(uR, false, rotation());
    gl.uniform2f(uS, s / Math.max(aspect, 1), s * Math.min(aspect, 1));
    gl.drawElements(gl.TRIANGLES, indices.length, indexType, 0);
  }

  var drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    view.az -= (e.clientX - drag.x) * 0.5;
    view.el = Math.max(-90, Math.min(90, view.el + (e.clientY - drag.y) * 0.5));
    drag = { x: e.clientX, y: e.clientY };
    draw();
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    view.zoom = Math.max(0.1, Math.min(50, view.zoom * Math.exp(-e.deltaY * 0.001)));
    draw();
  }, { passive: false });
  canvas.addEventListener("dblclick", function () {
    view.az = ISO.az; view.el = ISO.el; view.zoom = ISO.zoom;
    draw();
  });
  select.addEventListener("change", function () { setField(select.value); });

  setField(select.value);
  window.egregiumViewer = {
    ready: true,
    setField: function (key) { select.value = key; setField(key); },
    view: view,
    draw: draw
  };
})();
