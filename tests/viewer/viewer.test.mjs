// The viewer in headless Chromium against `pmc serve` on a generated sample archive: the page
// streams each model LOD by LOD with Range requests, decodes with the WebAssembly build of
// pmc's decoder, and must show the LOD table's counts, paint the canvas, stop at a byte budget
// or a LOD exactly, and the server must stop cleanly on SIGTERM.
// Run by run-browser-test.sh (PMC_BINARY: the pmc executable; PMC_SCREENSHOT: where to keep a
// screenshot of the viewer, optional).
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fetchJson, launchBrowser, makeArchive, makeTempDir, openViewer, paintedPixels,
         shownStats, startServer } from './browser.mjs';

const pmc = process.env.PMC_BINARY;
let work, server, base, browser, models;

before(async () => {
  work = makeTempDir('pmc-viewer-test-');
  const meshes = path.join(work, 'meshes');
  execFileSync(pmc, ['sample', meshes], { stdio: ['ignore', 'ignore', 'inherit'] });
  server = startServer(pmc, makeArchive(pmc, meshes, work));
  base = await server.listening;
  models = (await fetchJson(`${base}api/models?limit=1000`)).models;
  browser = await launchBrowser();
});

after(async () => {
  if (browser) await browser.close();
  if (server && server.child.exitCode === null) server.child.kill('SIGKILL');
  fs.rmSync(work, { recursive: true, force: true });
});

async function lodTable(name) {
  return (await fetchJson(`${base}api/models/${encodeURIComponent(name)}`)).lods;
}

function expectedError(lod) {
  return typeof lod.rms === 'number' || typeof lod.hausdorff === 'number' ? /^rms / : /^n\/a$/;
}

test('every model is streamed to its last LOD with the counts of the LOD table', async () => {
  assert.ok(models.length >= 3, `the sample archive has ${models.length} models`);
  for (const { name } of models) {
    const lods = await lodTable(name);
    const last = lods[lods.length - 1];
    const { page, state } = await openViewer(browser.context, base, { model: name });
    assert.equal(state.phase, 'done', `${name}: ${state.error}`);
    const shown = await shownStats(page);
    assert.equal(shown.lod, `${last.index} of ${last.index}`, name);
    assert.equal(shown.vertices, String(last.vertices), name);
    assert.equal(shown.faces, String(last.faces), name);
    assert.match(shown.error, expectedError(last), name);
    assert.equal(state.bytesReceived, last.bytes, name);
    const screenshot = name === 'bumpy_sphere' ? process.env.PMC_SCREENSHOT : undefined;
    const { painted, total } = await paintedPixels(page, screenshot);
    assert.ok(painted > total / 50, `${name}: ${painted} of ${total} pixels painted`);
    await page.close();
  }
});

test('one Range request per LOD, each starting where the last ended', async () => {
  const name = models[0].name;
  const lods = await lodTable(name);
  const { page, ranges } = await openViewer(browser.context, base, { model: name });
  const expected = lods.map((lod, i) => `bytes=${i === 0 ? 0 : lods[i - 1].bytes}-${lod.bytes - 1}`);
  assert.deepEqual(ranges, expected);
  await page.close();
});

test('a byte budget stops the download at the finest LOD that fits', async () => {
  const name = 'bumpy_sphere';
  const lods = await lodTable(name);
  assert.ok(lods.length >= 3, `${name} has ${lods.length} LODs`);
  const k = Math.floor(lods.length / 2);
  const budget = lods[k + 1].bytes - 1;  // one byte short of the next LOD
  const { page, state, ranges } = await openViewer(browser.context, base, { model: name, budget });
  assert.equal(state.phase, 'done', state.error);
  assert.equal(state.bytesReceived, lods[k].bytes);
  const lastByte = Math.max(...ranges.map((r) => Number(/-(\d+)$/.exec(r)[1])));
  assert.equal(lastByte, lods[k].bytes - 1, `requests: ${ranges.join(' ')}`);
  const shown = await shownStats(page);
  assert.equal(shown.lod, `${k} of ${lods.length - 1}`);
  assert.equal(shown.vertices, String(lods[k].vertices));
  assert.equal(shown.faces, String(lods[k].faces));
  await page.close();

  const tooSmall = await openViewer(browser.context, base, { model: name, budget: lods[0].bytes - 1 });
  assert.equal(tooSmall.state.phase, 'done');
  assert.deepEqual(tooSmall.ranges, []);
  assert.match(await tooSmall.page.textContent('#message'), /over the budget/);
  await tooSmall.page.close();
});

test('a chosen LOD stops the download at that LOD', async () => {
  const name = 'bumpy_sphere';
  const lods = await lodTable(name);
  const { page, state } = await openViewer(browser.context, base, { model: name, lod: 1 });
  assert.equal(state.phase, 'done', state.error);
  assert.equal(state.bytesReceived, lods[1].bytes);
  const shown = await shownStats(page);
  assert.equal(shown.faces, String(lods[1].faces));
  assert.equal(shown.vertices, String(lods[1].vertices));
  await page.close();
});

test('pmc serve stops cleanly on SIGTERM', async () => {
  server.child.kill('SIGTERM');
  const timer = setTimeout(() => server.child.kill('SIGKILL'), 5000);
  const { code, signal } = await server.exited;
  clearTimeout(timer);
  assert.equal(signal, null, `killed by ${signal}; log:\n${server.log()}`);
  assert.equal(code, 0, server.log());
});
