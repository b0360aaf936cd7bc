// The pmc viewer: lists the catalog (/api/models), fetches a model's LOD table
// (/api/models/NAME), then its stream with one Range request per LOD, and shows each LOD as
// soon as its bytes are in, decoded by pmc's own decoder in WebAssembly (decode_worker.js).
// It stops at the byte budget (the finest LOD whose bytes fit) or at the chosen LOD.
//
// URL parameters preset the controls and start loading: ?model=NAME&budget=50k&lod=3.
// window.pmcViewer exposes the state for tests and the console.
import { Renderer } from './renderer.js';
import { formatBytes, formatError, parseByteSize } from './format.js';

const $ = (id) => document.getElementById(id);

const state = {
  phase: 'starting', model: null, lods: [], targetLod: -1, bytesReceived: 0,
  shownLod: -1, vertices: 0, faces: 0, decodeMs: [], firstLodMs: null, lastLodMs: null,
  requests: [],
  error: null,
};
window.pmcViewer = state;

let renderer = null;
let worker = null;
let workerReady = null;
let loadGeneration = 0;
let abortController = null;

function setPhase(phase, message = '') {
  state.phase = phase;
  $('stat-state').textContent = phase;
  $('message').textContent = message;
  $('message').classList.toggle('error', phase === 'error');
  $('stop').disabled = phase !== 'loading';
}

function fail(message) {
  state.error = message;
  setPhase('error', message);
}

function startWorker() {
  worker = new Worker('decode_worker.js', { type: 'module' });
  workerReady = new Promise((resolve, reject) => {
    worker.addEventListener('message', function first(event) {
      if (!('ready' in event.data)) return;
      worker.removeEventListener('message', first);
      if (event.data.ready) resolve();
      else reject(new Error(event.data.error));
    });
    worker.addEventListener('error', () => reject(new Error(
      'the WebAssembly decoder (pmc_decoder.js) could not be loaded: build pmc with emscripten '
      + 'installed (deploy/install-deps.sh)')), { once: true });
  });
}

// One decode at a time; a prefix that arrives while one runs replaces any waiting one, so the
// page always moves to the finest LOD it has the bytes for.
const decodes = { running: false, waiting: null, nextId: 0, resolve: new Map(), msPerFace: 0 };

function decodeLatest(generation, bytes, lod) {
  decodes.waiting = { generation, bytes, lod };
  if (!decodes.running) runNextDecode();
}

function runNextDecode() {
  const job = decodes.waiting;
  decodes.waiting = null;
  if (!job) return;
  decodes.running = true;
  const id = decodes.nextId++;
  const copy = job.bytes.slice();
  worker.postMessage({ id, bytes: copy.buffer, maxLod: job.lod }, [copy.buffer]);
  decodes.resolve.set(id, job);
}

function onDecoded(event) {
  const result = event.data;
  if (!('id' in result)) return;
  const job = decodes.resolve.get(result.id);
  decodes.resolve.delete(result.id);
  decodes.running = false;
  if (job.generation === loadGeneration) show(job, result);
  runNextDecode();
}

function show(job, result) {
  if (!result.ok) {
    fail(`decode failed: ${result.error}`);
    return;
  }
  renderer.setMesh(result.positions, result.triangles);
  state.shownLod = result.lod;
  state.vertices = result.vertices;
  state.faces = result.faces;
  state.decodeMs.push(result.decodeMs);
  decodes.msPerFace = result.decodeMs / Math.max(1, result.faces);
  if (state.firstLodMs === null) {
    state.firstLodMs = performance.now();
    $('stat-first').textContent = `${state.firstLodMs.toFixed(0)} ms after opening`;
  }
  const lodRow = state.lods[result.lod];
  $('stat-lod').textContent = `${result.lod} of ${state.lods.length - 1}`;
  $('stat-vertices').textContent = String(result.vertices);
  $('stat-faces').textContent = String(result.faces);
  $('stat-error').textContent = formatError(lodRow);
  $('stat-decode').textContent =
    `${result.decodeMs.toFixed(1)} ms + ${result.triangulateMs.toFixed(1)} ms triangles`;
  if (result.lod === state.targetLod && state.phase === 'loading') {
    state.lastLodMs = performance.now();
    setPhase('done', `LOD ${result.lod} shown: ${formatBytes(state.bytesReceived)} of `
                     + `${formatBytes(state.lods[state.lods.length - 1].bytes)}`);
  }
}

// The LOD to stop at: the finest within the budget and at most the chosen LOD; -1 if none fits.
function chooseTarget(lods, budget, maxLod) {
  let target = -1;
  for (const lod of lods) {
    if ((budget === null || lod.bytes <= budget) && (maxLod === null || lod.index <= maxLod)) {
      target = lod.index;
    }
  }
  return target;
}

async function fetchRange(url, first, last, signal) {
  const response = await fetch(url, { headers: { Range: `bytes=${first}-${last}` }, signal });
  const bytes = new Uint8Array(await response.arrayBuffer());
  state.requests.push({ first, last, status: response.status });
  if (response.status === 206 && bytes.length === last - first + 1) return bytes;
  if (response.status === 200 && bytes.length > last) return bytes.subarray(first, last + 1);
  throw new Error(`${url}: bytes ${first}-${last} answered ${response.status}, `
                  + `${bytes.length} bytes`);
}

async function load() {
  const generation = ++loadGeneration;
  if (abortController) abortController.abort();
  abortController = new AbortController();
  const { signal } = abortController;
  Object.assign(state, { bytesReceived: 0, shownLod: -1, vertices: 0, faces: 0, decodeMs: [],
                         firstLodMs: state.firstLodMs, requests: [], error: null });
  renderer.clear();
  for (const id of ['stat-lod', 'stat-vertices', 'stat-faces', 'stat-error', 'stat-decode']) {
    $(id).textContent = '-';
  }
  $('stat-bytes').textContent = '0';
  const name = $('model').value;
  let budget;
  try {
    budget = parseByteSize($('budget').value);
  } catch (error) {
    fail(error.message);
    return;
  }
  const maxLod = $('max-lod').value === '' ? null : Number($('max-lod').value);
  setPhase('loading', `fetching ${name}`);
  try {
    const response = await fetch(`api/models/${encodeURIComponent(name)}`, { signal });
    const model = await response.json();
    if (!response.ok) throw new Error(model.error || `HTTP ${response.status}`);
    if (!model.stream_url) throw new Error(`${name} has no stream: ${model.error}`);
    state.model = model;
    state.lods = model.lods;
    fillLodChoices(model.lods, maxLod);
    state.targetLod = chooseTarget(model.lods, budget, maxLod);
    if (state.targetLod < 0) {
      setPhase('done', `LOD 0 needs ${formatBytes(model.lods[0].bytes)}: over the budget`);
      return;
    }
    await workerReady;
    await streamLods(generation, model, signal);
  } catch (error) {
    if (error.name !== 'AbortError' && generation === loadGeneration) fail(error.message);
  }
}

// Whether to decode LOD `lod` now or wait for a finer one: a LOD is skipped when the bytes of
// the target LOD should arrive (at the rate of the last request) before its decode would
// finish (estimated from the last decode's time per face). On a fast link the page then goes
// straight to the finest LOD; on a slow one it shows every LOD on the way.
function worthDecoding(lod, received, end, bytesPerMs) {
  if (lod === 0 || lod === state.targetLod || !decodes.msPerFace) return true;
  const remainingMs = (end - received) / bytesPerMs;
  return remainingMs > decodes.msPerFace * state.lods[lod].faces;
}

async function streamLods(generation, model, signal) {
  const end = model.lods[state.targetLod].bytes;
  const prefix = new Uint8Array(end);
  let received = 0;
  let bytesPerMs = 0;
  for (let lod = 0; lod <= state.targetLod; ++lod) {
    const lodEnd = model.lods[lod].bytes;
    if (lodEnd > received) {
      const startedMs = performance.now();
      prefix.set(await fetchRange(model.stream_url.replace(/^\//, ''), received, lodEnd - 1,
                                  signal), received);
      bytesPerMs = (lodEnd - received) / Math.max(0.1, performance.now() - startedMs);
      received = lodEnd;
    }
    if (generation !== loadGeneration) return;
    state.bytesReceived = received;
    $('stat-bytes').textContent = `${formatBytes(received)} of ${formatBytes(model.bytes)}`;
    if (worthDecoding(lod, received, end, bytesPerMs)) {
      decodeLatest(generation, prefix.subarray(0, received), lod);
    }
  }
}

function fillLodChoices(lods, selected) {
  const select = $('max-lod');
  select.replaceChildren(new Option('last', ''));
  for (const lod of lods) {
    select.add(new Option(`${lod.index} (${formatBytes(lod.bytes)}, ${lod.faces} faces)`,
                          String(lod.index)));
  }
  select.value = selected === null ? '' : String(selected);
}

async function listModels() {
  const models = [];
  for (let offset = 0; ; offset += 1000) {
    const response = await fetch(`api/models?offset=${offset}&limit=1000`);
    const page = await response.json();
    if (!response.ok) throw new Error(page.error || `HTTP ${response.status}`);
    models.push(...page.models);
    if (offset + page.models.length >= page.total || page.models.length === 0) return models;
  }
}

async function main() {
  const params = new URLSearchParams(location.search);
  try {
    renderer = new Renderer($('canvas'));
  } catch (error) {
    fail(error.message);
    return;
  }
  startWorker();
  worker.addEventListener('message', onDecoded);
  workerReady.catch((error) => fail(error.message));
  $('load').addEventListener('click', load);
  $('stop').addEventListener('click', () => {
    ++loadGeneration;
    if (abortController) abortController.abort();
    setPhase('stopped', `stopped after ${formatBytes(state.bytesReceived)}`);
  });
  try {
    const models = (await listModels()).filter((m) => m.bytes !== null);
    for (const m of models) $('model').add(new Option(`${m.name} (${m.faces} faces)`, m.name));
    if (params.has('model')) $('model').value = params.get('model');
    if (params.has('budget')) $('budget').value = params.get('budget');
    setPhase('idle', models.length ? '' : 'the catalog holds no streams');
    if (params.has('lod')) {
      const lod = params.get('lod');
      $('max-lod').replaceChildren(new Option('last', ''), new Option(lod, lod));
      $('max-lod').value = lod;
    }
    if (params.has('model')) await load();
  } catch (error) {
    fail(`cannot list the models: ${error.message}`);
  }
}

main();
