// Draws one triangle mesh with WebGL2: flat shading from screen-space derivatives (no normals
// to compute or upload), a headlight, and an orbit camera (drag to turn, wheel to zoom).

const VERTEX_SHADER = `#version 300 es
in vec3 position;
uniform mat4 modelView;
uniform mat4 projection;
out vec3 viewPosition;
void main() {
  vec4 p = modelView * vec4(position, 1.0);
  viewPosition = p.xyz;
  gl_Position = projection * p;
}`;

const FRAGMENT_SHADER = `#version 300 es
precision highp float;
in vec3 viewPosition;
out vec4 color;
void main() {
  vec3 normal = normalize(cross(dFdx(viewPosition), dFdy(viewPosition)));
  float light = abs(dot(normal, normalize(-viewPosition)));
  color = vec4(vec3(0.18, 0.36, 0.62) * (0.25 + 0.75 * light) + vec3(0.08), 1.0);
}`;

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    throw new Error(`shader: ${gl.getShaderInfoLog(shader)}`);
  }
  return shader;
}

function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0,
                           0, 0, (far + near) / (near - far), -1,
                           0, 0, (2 * far * near) / (near - far), 0]);
}

// Column-major: translate(0, 0, -distance) * rotateX(pitch) * rotateY(yaw) * translate(-centre).
function orbit(yaw, pitch, distance, centre) {
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const r = [cy, sp * sy, -cp * sy, 0, 0, cp, sp, 0, sy, -sp * cy, cp * cy, 0];
  const m = new Float32Array(16);
  for (let column = 0; column < 3; ++column) {
    for (let row = 0; row < 3; ++row) m[4 * column + row] = r[4 * column + row];
  }
  for (let row = 0; row < 3; ++row) {
    m[12 + row] = -(m[row] * centre[0] + m[4 + row] * centre[1] + m[8 + row] * centre[2]);
  }
  m[14] -= distance;
  m[15] = 1;
  return m;
}

export class Renderer {
  constructor(canvas) {
    this.canvas = canvas;
    const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.gl = gl;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error(`program: ${gl.getProgramInfoLog(program)}`);
    }
    this.program = program;
    this.uniforms = {
      modelView: gl.getUniformLocation(program, 'modelView'),
      projection: gl.getUniformLocation(program, 'projection'),
    };
    this.vao = gl.createVertexArray();
    this.positionBuffer = gl.createBuffer();
    this.indexBuffer = gl.createBuffer();
    this.indexCount = 0;
    this.view = { yaw: 0.6, pitch: 0.35, zoom: 1 };
    this.bounds = null;
    this.listen();
  }

  // Replaces the mesh. The camera frames the first mesh shown and keeps its place after.
  setMesh(positions, triangles) {
    const gl = this.gl;
    gl.bindVertexArray(this.vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.bufferData(gl.ARRAY_BUFFER, positions, gl.STATIC_DRAW);
    const location = gl.getAttribLocation(this.program, 'position');
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.indexBuffer);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, triangles, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    this.indexCount = triangles.length;
    if (!this.bounds) this.bounds = boundsOf(positions);
    this.draw();
  }

  clear() {
    this.indexCount = 0;
    this.bounds = null;
    this.draw();
  }

  draw() {
    const gl = this.gl;
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    gl.viewport(0, 0, width, height);
    gl.clearColor(1, 1, 1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (!this.indexCount || !this.bounds) return;
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.program);
    const { centre, radius } = this.bounds;
    const distance = (radius / Math.sin(Math.PI / 8)) * this.view.zoom;
    gl.uniformMatrix4fv(this.uniforms.projection, false,
                        perspective(Math.PI / 4, width / height, distance / 100, distance * 4));
    gl.uniformMatrix4fv(this.uniforms.modelView, false,
                        orbit(this.view.yaw, this.view.pitch, distance, centre));
    gl.bindVertexArray(this.vao);
    gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
    gl.bindVertexArray(null);
  }

  listen() {
    let last = null;
    this.canvas.addEventListener('pointerdown', (e) => {
      last = [e.clientX, e.clientY];
      this.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener('pointerup', () => { last = null; });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!last) return;
      this.view.yaw += (e.clientX - last[0]) * 0.01;
      this.view.pitch = Math.max(-1.5, Math.min(1.5, this.view.pitch + (e.clientY - last[1]) * 0.01));
      last = [e.clientX, e.clientY];
      this.draw();
    });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.view.zoom = Math.max(0.05, Math.min(20, this.view.zoom * Math.exp(e.deltaY * 0.001)));
      this.draw();
    }, { passive: false });
    window.addEventListener('resize', () => this.draw());
  }
}

function boundsOf(positions) {
  const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let axis = 0; axis < 3; ++axis) {
      low[axis] = Math.min(low[axis], positions[i + axis]);
      high[axis] = Math.max(high[axis], positions[i + axis]);
    }
  }
  const centre = low.map((l, axis) => (l + high[axis]) / 2);
  const radius = Math.max(1e-9, Math.hypot(high[0] - low[0], high[1] - low[1], high[2] - low[2]) / 2);
  return { centre, radius };
}
