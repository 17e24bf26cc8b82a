// A small JSON Schema checker for the subset the Foxglove JSON schemas use (type, properties,
// required, items, oneOf of consts, minimum, maximum), stricter than the viewers: a property the
// schema does not know is an error too (it would be a misspelt field). Returns the problems.
const TYPES = {
  object: (v) => v !== null && typeof v === 'object' && !Array.isArray(v),
  array: Array.isArray,
  string: (v) => typeof v === 'string',
  number: (v) => typeof v === 'number' && Number.isFinite(v),
  integer: Number.isInteger,
  boolean: (v) => typeof v === 'boolean',
};

export function checkSchema(schema, value, path = '$', problems = []) {
  if (schema.oneOf) {
    if (!schema.oneOf.some((s) => ('const' in s ? s.const === value : checkSchema(s, value, path, []).length === 0))) {
      problems.push(`${path}: ${JSON.stringify(value)} matches none of ${schema.title || 'oneOf'}`);
    }
    return problems;
  }
  const types = schema.type === undefined ? [] : [].concat(schema.type);
  if (types.length > 0 && !types.some((t) => TYPES[t] && TYPES[t](value))) {
    problems.push(`${path}: ${JSON.stringify(value)?.slice(0, 40)} is not ${types.join('|')}`);
    return problems;
  }
  if (typeof value === 'number') {
    if (schema.minimum !== undefined && value < schema.minimum) problems.push(`${path}: ${value} < ${schema.minimum}`);
    if (schema.maximum !== undefined && value > schema.maximum) problems.push(`${path}: ${value} > ${schema.maximum}`);
  }
  if (TYPES.object(value) && schema.properties) {
    for (const key of schema.required || []) {
      if (!(key in value)) problems.push(`${path}: missing ${key}`);
    }
    for (const [key, v] of Object.entries(value)) {
      if (!(key in schema.properties)) problems.push(`${path}: unknown property ${key}`);
      else checkSchema(schema.properties[key], v, `${path}.${key}`, problems);
    }
  }
  if (Array.isArray(value) && schema.items) value.forEach((v, i) => checkSchema(schema.items, v, `${path}[${i}]`, problems));
  return problems;
}
