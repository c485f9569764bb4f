// Compiles a .ksy file with the Kaitai Struct compiler's JavaScript API (the npm package has no
// command line) and writes the generated sources into an output folder.
//   node compile_ksy.mjs INPUT.ksy OUTDIR [LANGUAGE] [--debug]
// LANGUAGE defaults to python. --debug records each field's start and end offsets (`_debug`),
// which tests use to check the .ksy layout against schemas/ARCHIVE.md; it also turns off the
// automatic `_read()` call in constructors.
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const require = createRequire(import.meta.url);
const compiler = require("kaitai-struct-compiler");
const yaml = require("js-yaml");

const args = process.argv.slice(2).filter((a) => a !== "--debug");
const debug = process.argv.includes("--debug");
if (args.length < 2 || args.length > 3) {
  console.error("usage: node compile_ksy.mjs INPUT.ksy OUTDIR [LANGUAGE] [--debug]");
  process.exit(2);
}
const [input, outdir, language = "python"] = args;

try {
  const ksy = yaml.load(fs.readFileSync(input, "utf8"));
  const importer = {
    importYaml(name) {
      const file = path.resolve(path.dirname(input), name + ".ksy");
      return Promise.resolve(yaml.load(fs.readFileSync(file, "utf8")));
    },
  };
  const files = await compiler.compile(language, ksy, importer, debug);
  fs.mkdirSync(outdir, { recursive: true });
  for (const [name, text] of Object.entries(files)) {
    fs.writeFileSync(path.join(outdir, name), text);
    console.log(`compile_ksy: wrote ${path.join(outdir, name)} (compiler ${compiler.version})`);
  }
} catch (error) {
  console.error(`compile_ksy: ${input}: ${error && error.stack ? error.stack : error}`);
  process.exit(1);
}
