// Decodes stream prefixes off the page's thread with pmc's own decoder (pmc_decoder.js/.wasm,
// the codec compiled to WebAssembly). Message in: {id, bytes: ArrayBuffer, maxLod}. Message out:
// {id, ok: true, lod, lodCount, vertices, faces, positions: Float32Array, triangles: Uint32Array,
// decodeMs, triangulateMs} or {id, ok: false, error}. The first message out is {ready: true} once the module
// has loaded, or {ready: false, error} when it cannot be.
import createPmcDecoder from './pmc_decoder.js';

let decoder = null;

function decode({ id, bytes, maxLod }) {
  const input = new Uint8Array(bytes);
  const started = performance.now();
  const buffer = decoder._pmc_buffer(input.length);
  decoder.HEAPU8.set(input, buffer);
  const status = decoder._pmc_decode(input.length, maxLod);
  if (status !== 0) {
    return { id, ok: false, error: decoder.UTF8ToString(decoder._pmc_error()) };
  }
  const decodeMs = performance.now() - started;
  decoder._pmc_triangulate();
  const triangulateMs = performance.now() - started - decodeMs;
  const vertices = decoder._pmc_vertex_count();
  const triangleCount = decoder._pmc_triangle_count();
  // Copies: the module's memory is reused by the next decode and may grow (detaching views).
  const positions = new Float32Array(decoder.HEAPF32.buffer, decoder._pmc_positions(),
                                     3 * vertices).slice();
  const triangles = new Uint32Array(decoder.HEAPU32.buffer, decoder._pmc_triangles(),
                                    3 * triangleCount).slice();
  return {
    id, ok: true, lod: decoder._pmc_lod(), lodCount: decoder._pmc_lod_count(), vertices,
    faces: decoder._pmc_face_count(), positions, triangles, decodeMs, triangulateMs,
  };
}

createPmcDecoder().then((module) => {
  decoder = module;
  self.postMessage({ ready: true });
}, (error) => self.postMessage({ ready: false, error: String(error) }));

self.onmessage = (event) => {
  const result = decode(event.data);
  const transfer = result.ok ? [result.positions.buffer, result.triangles.buffer] : [];
  self.postMessage(result, transfer);
};
