// `wavanim rd` plots (SVG) as pictures and bake / eval reports (JSON) as tables.
function cell(value) {
  if (typeof value === 'number') return Number.isInteger(value) ? String(value) : value.toPrecision(4);
  if (value === null || value === undefined) return '';
  if (typeof value === 'object') return JSON.stringify(value);
  return String(value);
}

function table(rows) {
  const t = document.createElement('table');
  const columns = [...new Set(rows.flatMap((r) => Object.keys(r)))];
  const head = t.insertRow();
  for (const c of columns) head.appendChild(document.createElement('th')).textContent = c;
  for (const r of rows) {
    const tr = t.insertRow();
    for (const c of columns) tr.insertCell().textContent = cell(r[c]);
  }
  return t;
}

// Adds a report to `container`: name, then the picture or the tables.
export function showReport(container, name, bytes) {
  const box = document.createElement('div');
  box.className = 'report';
  box.appendChild(document.createElement('h3')).textContent = name;
  const text = new TextDecoder().decode(bytes);
  if (name.toLowerCase().endsWith('.svg')) {
    const img = document.createElement('img');
    img.alt = name;
    img.src = URL.createObjectURL(new Blob([bytes], { type: 'image/svg+xml' }));
    box.appendChild(img);
  } else {
    let json;
    try {
      json = JSON.parse(text);
    } catch (e) {
      throw new Error(`${name}: not JSON (${e.message})`);
    }
    const scalars = {};
    const lists = [];
    for (const [k, v] of Object.entries(Array.isArray(json) ? { items: json } : json)) {
      if (Array.isArray(v) && v.every((x) => x && typeof x === 'object' && !Array.isArray(x))) lists.push([k, v]);
      else scalars[k] = v;
    }
    if (Object.keys(scalars).length) box.appendChild(table(Object.entries(scalars).map(([k, v]) => ({ field: k, value: v }))));
    for (const [k, v] of lists) {
      box.appendChild(document.createElement('h4')).textContent = `${k} (${v.length})`;
      box.appendChild(table(v));
    }
  }
  container.appendChild(box);
}
