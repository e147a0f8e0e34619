// A node test reporter that writes each test file's time (the sum of its top-level tests'
// durations) and its count of tests, longest first: where the browser suite's minutes go.
export default async function* fileTimes(source) {
  const files = new Map();
  for await (const event of source) {
    if (event.type !== 'test:pass' && event.type !== 'test:fail') continue;
    const { file, nesting, name, details } = event.data;
    if (!file || nesting !== 0 || name === file) continue;
    const entry = files.get(file) ?? { ms: 0, tests: 0, failed: 0 };
    entry.ms += details?.duration_ms ?? 0;
    entry.tests += 1;
    if (event.type === 'test:fail') entry.failed += 1;
    files.set(file, entry);
  }
  const rows = [...files].sort((a, b) => b[1].ms - a[1].ms);
  for (const [file, { ms, tests, failed }] of rows) {
    yield `${(ms / 1000).toFixed(1).padStart(7)} s  ${String(tests).padStart(3)} tests${failed ? ` (${failed} failed)` : ''}  ${file.split('/').pop()}\n`;
  }
}
