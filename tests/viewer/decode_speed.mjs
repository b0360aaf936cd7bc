// WebAssembly decode speed, for comparison with the native decoder's (`pmc bench`):
//   node tests/viewer/decode_speed.mjs BUILD/viewer STREAM.pmc [RUNS]
// Decodes the whole stream RUNS times (default 5) with the viewer's pmc_decoder.wasm under
// node and prints the median time of pmc::codec::decode (pmc_decode: what `pmc bench` times
// natively) and, apart, of the viewer's triangulation of the result (pmc_triangulate).
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [viewerDir, streamPath, runsText = '5'] = process.argv.slice(2);
// This emscripten's ES module output still names CommonJS globals when it runs under node.
globalThis.__dirname = path.resolve(viewerDir);
globalThis.require = createRequire(import.meta.url);
const { default: createPmcDecoder } =
  await import(pathToFileURL(path.resolve(viewerDir, 'pmc_decoder.js')).href);
// Handed the bytes directly: this emscripten's loader cannot fetch a file path under node.
const decoder = await createPmcDecoder({
  wasmBinary: fs.readFileSync(path.join(viewerDir, 'pmc_decoder.wasm')),
});
const stream = fs.readFileSync(streamPath);
const times = [], triangulateTimes = [];
for (let run = 0; run < Number(runsText); ++run) {
  decoder.HEAPU8.set(stream, decoder._pmc_buffer(stream.length));
  const started = performance.now();
  const status = decoder._pmc_decode(stream.length, 0xffffffff);
  times.push(performance.now() - started);
  if (status !== 0) throw new Error(decoder.UTF8ToString(decoder._pmc_error()));
  const triangulateStarted = performance.now();
  decoder._pmc_triangulate();
  triangulateTimes.push(performance.now() - triangulateStarted);
}
const median = (values) => Number(values.sort((a, b) => a - b)[values.length >> 1].toFixed(1));
console.log(JSON.stringify({
  stream: streamPath, bytes: stream.length, lod: decoder._pmc_lod(),
  vertices: decoder._pmc_vertex_count(), faces: decoder._pmc_face_count(),
  runs: times.length, decode_median_ms: median(times),
  triangulate_median_ms: median(triangulateTimes),
}));
