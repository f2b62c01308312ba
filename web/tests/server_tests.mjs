// `wavanim view` as a server: only loopback, only the given files, a clear
// error for a port in use.
import net from 'node:net';
import { readFileSync } from 'node:fs';
import { check, assert, startViewer, runToEnd } from './harness.mjs';

// A raw HTTP/1.0 GET of `path` exactly as written (fetch would normalise "../").
function rawGet(port, path) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, '127.0.0.1', () => socket.write(`GET ${path} HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n`));
    let data = '';
    socket.on('data', (d) => { data += d.toString('latin1'); });
    socket.on('end', () => resolve(Number(data.split(' ')[1])));
    socket.on('error', reject);
  });
}

// The local addresses of the sockets listening on `port` (/proc/net/tcp and tcp6).
function listeningAddresses(port) {
  const hex = port.toString(16).toUpperCase().padStart(4, '0');
  const found = [];
  for (const table of ['/proc/net/tcp', '/proc/net/tcp6']) {
    let text = '';
    try {
      text = readFileSync(table, 'utf8');
    } catch {
      continue;
    }
    for (const line of text.split('\n').slice(1)) {
      const f = line.trim().split(/\s+/);
      if (f.length > 3 && f[3] === '0A' && f[1].endsWith(`:${hex}`)) found.push(f[1].split(':')[0]);
    }
  }
  return found;
}

export async function serverTests(wavanim, fx) {
  const { url, port, process: server } = await startViewer(wavanim, [fx.bvh, fx.wclip]);
  try {
    await check('view serves the page, the listing and the given files', async () => {
      assert((await fetch(url)).status === 200, 'GET / is not 200');
      const listing = await (await fetch(`${url}files.json`)).json();
      assert(listing.files.map((f) => f.name).join() === 'walk.bvh,walk.wclip', `listing ${JSON.stringify(listing)}`);
      const bytes = new Uint8Array(await (await fetch(`${url}files/walk.bvh`)).arrayBuffer());
      assert(Buffer.compare(Buffer.from(bytes), readFileSync(fx.bvh)) === 0, 'files/walk.bvh differs from the file');
      const wasm = await fetch(`${url}wavanim_viewer.wasm`);
      assert(wasm.headers.get('content-type') === 'application/wasm', `wasm served as ${wasm.headers.get('content-type')}`);
    });
    await check('view answers 404 for any path it was not given', async () => {
      for (const path of ['/../../etc/passwd', '/files/../files.json', '/files/../../walk.bvh', '/%2e%2e/%2e%2e/etc/passwd', '/etc/passwd',
        '/files/walk.glb', '/files/', '/files/walk.bvh/..', '/index.html/../files.json', '//etc/passwd', '/files/%2e%2e%2fwalk.glb']) {
        const status = await rawGet(port, path);
        assert(status === 404 || status === 400, `GET ${path}: ${status}`);
      }
      // walk.glb is in the same folder as walk.bvh but was not given.
      assert((await fetch(`${url}files/walk.glb`)).status === 404, 'a file beside a given one is served');
    });
    await check('view binds loopback only', async () => {
      const addresses = listeningAddresses(port);
      assert(addresses.length > 0, `no listening socket on port ${port}`);
      for (const a of addresses) assert(a === '0100007F', `listens on ${a} (not 127.0.0.1)`);
    });
    await check('view refuses a port in use with a clear error', async () => {
      const r = await runToEnd(wavanim, ['view', fx.bvh, '--port', String(port)]);
      assert(r.code === 1, `exit code ${r.code}`);
      assert(/127\.0\.0\.1:\d+: .*in use.*--port/i.test(r.stderr), `message: ${r.stderr}`);
    });
    await check('view of a folder serves the files in it that the viewer opens', async () => {
      const folder = await startViewer(wavanim, [fx.dir]);
      try {
        const listing = await (await fetch(`${folder.url}files.json`)).json();
        const names = listing.files.map((f) => f.name);
        assert(names.join() === [...names].sort().join() && names.includes('walk.bvh') && names.includes('walk.wclip') && names.includes('basis.svg'),
          `listing ${names}`);
        assert(!names.includes('notes.txt'), 'a .txt file is listed');
        assert((await fetch(`${folder.url}files/notes.txt`)).status === 404, 'a .txt file in the folder is served');
      } finally {
        folder.process.kill('SIGTERM');
      }
    });
    await check('view refuses a missing file and an unknown type', async () => {
      const missing = await runToEnd(wavanim, ['view', `${fx.dir}/nothere.bvh`, '--port', '0']);
      assert(missing.code === 1 && missing.stderr.includes('nothere.bvh'), `missing: ${missing.code} ${missing.stderr}`);
      const unknown = await runToEnd(wavanim, ['view', fx.unknown, '--port', '0']);
      assert(unknown.code === 1 && unknown.stderr.includes('does not open'), `unknown type: ${unknown.code} ${unknown.stderr}`);
    });
  } finally {
    server.kill('SIGTERM');
  }
}
