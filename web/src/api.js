// The studio's JSON API (docs/SERVER.md). Same origin; the access token, when the page was opened
// with ?token=, also goes in an Authorization header (the server sets a cookie as well, which
// <audio>, EventSource and the model loader rely on).
const token = new URLSearchParams(location.search).get('token');

function headers(extra = {}) {
  return token ? { ...extra, Authorization: `Bearer ${token}` } : extra;
}

// A URL for elements that cannot send headers.
export function url(path) {
  return token ? `${path}${path.includes('?') ? '&' : '?'}token=${encodeURIComponent(token)}` : path;
}

// Resolves to {status, body}; body is the parsed JSON (or {error} for a non-JSON answer).
async function request(method, path, body) {
  const init = { method, headers: headers(), credentials: 'same-origin' };
  if (body instanceof FormData) {
    init.body = body;
  } else if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers = headers({ 'Content-Type': 'application/json' });
  }
  const res = await fetch(path, init);
  let json;
  try {
    json = await res.json();
  } catch {
    json = { error: `error: HTTP ${res.status}` };
  }
  return { status: res.status, body: json };
}

export const api = {
  status: () => request('GET', '/api/status'),
  vocabulary: () => request('GET', '/api/vocabulary'),
  validate: (subtitles, duration) => request('POST', '/api/validate', { subtitles, duration }),
  songs: () => request('GET', '/api/songs'),
  song: (id) => request('GET', `/api/songs/${id}`),
  upload: (form) => request('POST', '/api/songs', form),
  regenerate: (id, subtitles, from, video) => request('POST', `/api/songs/${id}/runs`, { subtitles, from, video }),
  subtitles: (id, run) => request('GET', `/api/songs/${id}/runs/${run}/subtitles`),
  analysis: (id, run) => request('GET', `/api/songs/${id}/runs/${run}/files/analysis.json`),
};

export const paths = {
  audio: (id) => url(`/api/songs/${id}/audio`),
  events: (id) => url(`/api/songs/${id}/events`),
  file: (id, run, name, download = false) =>
    url(`/api/songs/${id}/runs/${run}/files/${name}${download ? '?download=1' : ''}`),
};
