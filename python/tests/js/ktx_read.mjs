// Reads KTX2 files with ktx-parse (Don McCurdy's parser, used by three.js and glTF-Transform)
// and prints what it finds as JSON: the header, the DFD's color model and each level's bytes.
import { read } from 'ktx-parse';
import { readFileSync } from 'fs';
const out = {};
for (const f of process.argv.slice(2)) {
  const c = read(new Uint8Array(readFileSync(f)));
  out[f] = {
    vkFormat: c.vkFormat, width: c.pixelWidth, height: c.pixelHeight, depth: c.pixelDepth,
    layers: c.layerCount, faces: c.faceCount, supercompression: c.supercompressionScheme,
    colorModel: c.dataFormatDescriptor[0].colorModel,
    levels: c.levels.map(l => Buffer.from(l.levelData).toString('base64')),
  };
}
process.stdout.write(JSON.stringify(out));
