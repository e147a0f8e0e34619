// One Chromium for the whole browser suite (tests/e2e/run.sh starts it, and stops it at the end):
// each test file connects to it (helpers.mjs) instead of launching its own. A launch costs about
// 2 CPU-s, and a fresh browser's first editor page 4 instead of 1.3 (its GPU process compiles the
// shaders again): 26 files paid that, 26 times. Prints the endpoint on its first line.
import { chromium } from 'playwright-core';
import { chromiumArgs } from './helpers.mjs';

const server = await chromium.launchServer({ executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs });
console.log(server.wsEndpoint());
const stop = async () => { await server.close(); process.exit(0); };
process.on('SIGTERM', stop);
process.on('SIGINT', stop);
