// Checks a JSON value against a schema of an OpenAPI 3.0 document: the subset the served
// document uses ($ref, allOf, anyOf, type with nullable, enum, properties, required, items,
// additionalProperties). Returns a list of "path: problem" strings, empty when it fits.
export function check(doc, schema, value, path = '$') {
  if (schema.$ref) return check(doc, resolveRef(doc, schema.$ref), value, path);
  const out = [];
  if (schema.allOf) for (const s of schema.allOf) out.push(...check(doc, s, value, path));
  // anyOf (a number or a keyword such as density_scaling's "auto"): one branch must fit.
  if (schema.anyOf && !schema.anyOf.some((s) => check(doc, s, value, path).length === 0))
    out.push(`${path}: ${JSON.stringify(value)?.slice(0, 40)} fits none of anyOf`);
  if (value === null) return schema.nullable || !schema.type ? out : [...out, `${path}: null, want ${schema.type}`];
  if (schema.type && !isType(schema.type, value)) return [...out, `${path}: ${JSON.stringify(value)?.slice(0, 40)}, want ${schema.type}`];
  if (schema.enum && !schema.enum.includes(value)) out.push(`${path}: ${JSON.stringify(value)} not one of ${schema.enum.join(', ')}`);
  if (schema.type === 'array' && schema.items) value.forEach((v, i) => out.push(...check(doc, schema.items, v, `${path}[${i}]`)));
  if (schema.type === 'object' || schema.properties) {
    for (const k of schema.required || []) if (!(k in value)) out.push(`${path}: missing ${k}`);
    for (const [k, v] of Object.entries(value)) {
      if (schema.properties?.[k]) out.push(...check(doc, schema.properties[k], v, `${path}.${k}`));
      else if (schema.additionalProperties === false) out.push(`${path}: unexpected ${k}`);
      else if (typeof schema.additionalProperties === 'object') out.push(...check(doc, schema.additionalProperties, v, `${path}.${k}`));
    }
  }
  return out;
}

function isType(type, v) {
  if (type === 'integer') return Number.isInteger(v);
  if (type === 'number') return typeof v === 'number';
  if (type === 'array') return Array.isArray(v);
  if (type === 'object') return v !== null && typeof v === 'object' && !Array.isArray(v);
  return typeof v === type;
}

function resolveRef(doc, ref) {
  const node = ref.replace(/^#\//, '').split('/').reduce((n, key) => n?.[key], doc);
  if (!node) throw new Error(`the document has no ${ref}`);
  return node;
}

// The schema of the 200 (or 201) JSON answer of `method path` ({id}-style path).
export function responseSchema(doc, method, path, status = '200') {
  const op = doc.paths[path]?.[method];
  if (!op) throw new Error(`the document has no ${method.toUpperCase()} ${path}`);
  const schema = op.responses[status]?.content?.['application/json']?.schema;
  if (!schema) throw new Error(`the document gives no JSON schema for ${status} of ${method.toUpperCase()} ${path}`);
  return schema;
}
