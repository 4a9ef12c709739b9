// GET with HTTP Digest (RFC 7616, MD5 or SHA-256, qop=auth) for the checks' snapshots: the
// `onvif` package gives the snapshot URI but does not fetch it. Test code only.
'use strict';
const crypto = require('crypto');
const http = require('http');

const hash = (algorithm, s) =>
  crypto.createHash(/^sha-256$/i.test(algorithm || '') ? 'sha256' : 'md5').update(s).digest('hex');

function get(url, user, password, authorization) {
  return new Promise((resolve, reject) => {
    const u = new URL(url);
    const headers = authorization ? { Authorization: authorization } : {};
    const req = http.request({ hostname: u.hostname, port: u.port, path: u.pathname + u.search, headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
    });
    req.on('error', reject);
    req.end();
  });
}

async function digestGet(url, user, password) {
  const first = await get(url, user, password);
  if (first.status !== 401) return first;
  const challenge = first.headers['www-authenticate'] || '';
  const p = {};
  challenge.replace(/(\w+)="?([^",]*)"?/g, (_, k, v) => { p[k] = v; });
  const u = new URL(url);
  const uri = u.pathname + u.search;
  const cnonce = crypto.randomBytes(8).toString('hex');
  const nc = '00000001';
  const algorithm = p.algorithm || 'MD5';
  const ha1 = hash(algorithm, `${user}:${p.realm}:${password}`);
  const ha2 = hash(algorithm, `GET:${uri}`);
  const response = hash(algorithm, `${ha1}:${p.nonce}:${nc}:${cnonce}:auth:${ha2}`);
  const auth = `Digest username="${user}", realm="${p.realm}", nonce="${p.nonce}", uri="${uri}", ` +
               `algorithm=${algorithm}, qop=auth, ` +
               `nc=${nc}, cnonce="${cnonce}", response="${response}"` + (p.opaque ? `, opaque="${p.opaque}"` : '');
  return get(url, user, password, auth);
}

module.exports = { digestGet };
