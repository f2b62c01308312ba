// A small test harness for the viewer's tests: named checks that record
// failures without stopping the run, subprocess helpers and `wavanim view`
// started on a free port.
import { spawn, execFileSync } from 'node:child_process';

export const results = [];

export async function check(name, fn) {
  const start = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`[ OK ] ${name} (${Date.now() - start} ms)`);
  } catch (e) {
    results.push({ name, ok: false, error: e.stack ?? String(e) });
    console.log(`[FAIL] ${name}: ${e.stack ?? e}`);
  }
}

export function assert(condition, message) {
  if (!condition) throw new Error(message);
}

export function run(program, args) {
  return execFileSync(program, args, { encoding: 'utf8', maxBuffer: 256 << 20 });
}

// Starts `wavanim view ARGS --port 0` and resolves with { url, process } once it prints its URL.
export function startViewer(wavanim, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(wavanim, ['view', ...args, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`wavanim view printed no URL in 20 s: ${out}${err}`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[0], port: Number(m[1]), process: child });
      }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`wavanim view exited with ${code}: ${err}`));
    });
  });
}

// Runs a command to its end: { code, stdout, stderr }.
export function runToEnd(program, args, timeoutMs = 20000) {
  return new Promise((resolve, reject) => {
    const child = spawn(program, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '', stderr = '';
    child.stdout.on('data', (d) => { stdout += d; });
    child.stderr.on('data', (d) => { stderr += d; });
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`${program} ${args.join(' ')} did not end in ${timeoutMs} ms`));
    }, timeoutMs);
    child.on('exit', (code) => {
      clearTimeout(timer);
      resolve({ code, stdout, stderr });
    });
  });
}
