// Replays Tessera frame traces (docs/trace-format.md) on Dawn and reads back every requested
// texture. Usage:
//   node replay.mjs --backend swiftshader|llvmpipe --wgsl DIR --out DIR [--repeat N] TRACE.json...
// For each trace writes OUT/<trace name>/<readback name>.bin (rows tightly packed) and
// OUT/<trace name>/readback.json; with --repeat N also times N replays of the submits
// (each frame submitted and awaited) and writes timing.json (milliseconds per frame).
import fs from 'node:fs';
import path from 'node:path';

const args = process.argv.slice(2);
const opt = { backend: 'swiftshader', wgsl: null, out: 'dawn-out', repeat: 0, traces: [] };
for (let i = 0; i < args.length; ++i) {
  const a = args[i];
  if (a === '--backend') opt.backend = args[++i];
  else if (a === '--wgsl') opt.wgsl = args[++i];
  else if (a === '--out') opt.out = args[++i];
  else if (a === '--repeat') opt.repeat = Number(args[++i]);
  else opt.traces.push(a);
}
if (!opt.wgsl || opt.traces.length === 0) {
  console.error('usage: node replay.mjs --backend swiftshader|llvmpipe --wgsl DIR --out DIR [--repeat N] TRACE.json...');
  process.exit(2);
}

// The backend is chosen by environment before dawn.node loads its Vulkan or EGL loader.
let createArgs;
if (opt.backend === 'swiftshader') {
  const icd = '/usr/lib/chromium/vk_swiftshader_icd.json'; // from Debian's chromium-common
  if (!fs.existsSync(icd)) { console.error(`dawn-replay: ${icd} is missing (apt-get install chromium-common)`); process.exit(1); }
  process.env.VK_ICD_FILENAMES = icd;
  createArgs = ['backend=vulkan'];
} else if (opt.backend === 'llvmpipe') {
  process.env.EGL_PLATFORM = 'surfaceless';
  createArgs = ['backend=opengles'];
} else {
  console.error(`dawn-replay: unknown backend '${opt.backend}'`);
  process.exit(2);
}
const { create, globals } = await import('webgpu');
Object.assign(globalThis, globals);
// dawn.node crashes if this object is garbage-collected while devices live: keep it referenced.
globalThis.__tesseraGpu = create(createArgs);

// An adapter creates one device, so each trace asks for its own.
async function newAdapter() {
  const a = await globalThis.__tesseraGpu.requestAdapter(opt.backend === 'llvmpipe' ? { featureLevel: 'compatibility' } : {});
  if (!a) throw new Error('no adapter');
  return a;
}

const wgslCache = new Map();
function wgsl(file) {
  if (!wgslCache.has(file)) wgslCache.set(file, fs.readFileSync(path.join(opt.wgsl, file), 'utf8'));
  return wgslCache.get(file);
}

async function replay(tracePath) {
  const trace = JSON.parse(fs.readFileSync(tracePath, 'utf8'));
  const blobs = fs.readFileSync(path.join(path.dirname(tracePath), trace.blobs));
  const blob = (b) => new Uint8Array(blobs.buffer, blobs.byteOffset + b.offset, b.size);
  const adapter = await newAdapter();
  const device = await adapter.requestDevice();
  const errors = [];
  device.addEventListener('uncapturederror', (e) => errors.push(e.error.message));
  device.pushErrorScope('validation');
  const obj = new Map();
  const views = (v) => obj.get(v.texture).createView({
    format: v.format, dimension: v.dimension, aspect: v.aspect, baseMipLevel: v.baseMipLevel,
    mipLevelCount: v.mipLevelCount, baseArrayLayer: v.baseArrayLayer, arrayLayerCount: v.arrayLayerCount });
  const submits = [];
  for (const c of trace.commands) {
    switch (c.op) {
      case 'createBuffer': obj.set(c.id, device.createBuffer({ label: c.label, size: c.size, usage: c.usage })); break;
      case 'writeBuffer': device.queue.writeBuffer(obj.get(c.buffer), c.offset, blob(c.data)); break;
      case 'createTexture':
        obj.set(c.id, device.createTexture({ label: c.label, size: c.size, mipLevelCount: c.mipLevelCount,
          sampleCount: c.sampleCount, dimension: c.dimension, format: c.format, usage: c.usage }));
        break;
      case 'writeTexture':
        device.queue.writeTexture({ texture: obj.get(c.texture), mipLevel: c.mipLevel, origin: c.origin }, blob(c.data),
          { bytesPerRow: c.bytesPerRow, rowsPerImage: c.rowsPerImage }, c.size);
        break;
      case 'createSampler': { const { op, id, ...d } = c; obj.set(id, device.createSampler(d)); break; }
      case 'createBindGroupLayout': obj.set(c.id, device.createBindGroupLayout({ label: c.label, entries: c.entries })); break;
      case 'createPipelineLayout':
        obj.set(c.id, device.createPipelineLayout({ label: c.label, bindGroupLayouts: c.bindGroupLayouts.map((i) => obj.get(i)) }));
        break;
      case 'createShaderModule': {
        const m = device.createShaderModule({ label: c.label, code: wgsl(c.wgsl) });
        const info = await m.getCompilationInfo();
        for (const msg of info.messages)
          if (msg.type === 'error') throw new Error(`${c.wgsl}:${msg.lineNum}:${msg.linePos}: ${msg.message}`);
        obj.set(c.id, m);
        break;
      }
      case 'createRenderPipeline': {
        const d = structuredClone(c);
        d.layout = c.layout === 'auto' ? 'auto' : obj.get(c.layout);
        d.vertex.module = obj.get(c.vertex.module);
        if (d.fragment) d.fragment.module = obj.get(c.fragment.module);
        if (d.primitive.unclippedDepth === false) delete d.primitive.unclippedDepth; // feature-gated key
        obj.set(c.id, device.createRenderPipeline(d));
        break;
      }
      case 'createBindGroup': {
        const layout = c.layout.pipeline !== undefined ? obj.get(c.layout.pipeline).getBindGroupLayout(c.layout.group)
                                                         : obj.get(c.layout.layout);
        const entries = c.entries.map((e) => ({
          binding: e.binding,
          resource: e.buffer !== undefined ? { buffer: obj.get(e.buffer), offset: e.offset, size: e.size }
                  : e.sampler !== undefined ? obj.get(e.sampler) : views(e.textureView) }));
        obj.set(c.id, device.createBindGroup({ label: c.label, layout, entries }));
        break;
      }
      case 'submit': submits.push(c); encodeAndSubmit(c); break;
      default: throw new Error(`unknown trace op ${c.op}`);
    }
  }
  function encodeAndSubmit(c) {
    const enc = device.createCommandEncoder({ label: c.label });
    for (const cmd of c.commands) {
      if (cmd.type === 'renderPass') {
        const desc = { label: cmd.label, colorAttachments: cmd.colorAttachments.map((a) => a && ({
          view: views(a.view), resolveTarget: a.resolveTarget ? views(a.resolveTarget) : undefined,
          loadOp: a.loadOp, storeOp: a.storeOp, clearValue: a.clearValue })) };
        if (cmd.depthStencilAttachment) {
          const { view, ...rest } = cmd.depthStencilAttachment;
          desc.depthStencilAttachment = { view: views(view), ...rest };
        }
        const pass = enc.beginRenderPass(desc);
        for (const d of cmd.draws) {
          pass.setPipeline(obj.get(d.pipeline));
          for (const g of d.bindGroups) pass.setBindGroup(g.index, obj.get(g.group), g.dynamicOffsets);
          for (const v of d.vertexBuffers) pass.setVertexBuffer(v.slot, obj.get(v.buffer), v.offset, v.size);
          pass.setViewport(...d.viewport);
          pass.setScissorRect(...d.scissor);
          pass.setBlendConstant(d.blendConstant);
          pass.setStencilReference(d.stencilReference);
          if (d.indexed) {
            pass.setIndexBuffer(obj.get(d.indexBuffer.buffer), d.indexBuffer.format, d.indexBuffer.offset, d.indexBuffer.size);
            pass.drawIndexed(d.count, d.instanceCount, d.first, d.baseVertex, d.firstInstance);
          } else {
            pass.draw(d.count, d.instanceCount, d.first, d.firstInstance);
          }
        }
        pass.end();
      } else if (cmd.type === 'copyBufferToBuffer') {
        enc.copyBufferToBuffer(obj.get(cmd.src), cmd.srcOffset, obj.get(cmd.dst), cmd.dstOffset, cmd.size);
      } else if (cmd.type === 'copyTextureToTexture') {
        enc.copyTextureToTexture({ texture: obj.get(cmd.src.texture), mipLevel: cmd.src.mipLevel, origin: cmd.src.origin },
          { texture: obj.get(cmd.dst.texture), mipLevel: cmd.dst.mipLevel, origin: cmd.dst.origin }, cmd.size);
      }
    }
    device.queue.submit([enc.finish()]);
  }
  const texelBytes = { 'r8unorm': 1, 'rg8unorm': 2, 'rgba8unorm': 4, 'rgba8unorm-srgb': 4, 'bgra8unorm': 4,
    'bgra8unorm-srgb': 4, 'rgb10a2unorm': 4, 'r16float': 2, 'rg16float': 4, 'rgba16float': 8, 'r32float': 4,
    'rg32float': 8, 'rgba32float': 16, 'depth32float': 4, 'depth16unorm': 2, 'rg11b10ufloat': 4 };
  const outDir = path.join(opt.out, path.basename(tracePath, '.json'));
  fs.mkdirSync(outDir, { recursive: true });
  const manifest = [];
  for (const r of trace.readback) {
    const tb = texelBytes[r.format];
    const row = r.width * tb, padded = Math.ceil(row / 256) * 256;
    const buf = device.createBuffer({ size: padded * r.height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
    const enc = device.createCommandEncoder();
    enc.copyTextureToBuffer({ texture: obj.get(r.texture) }, { buffer: buf, bytesPerRow: padded, rowsPerImage: r.height },
      [r.width, r.height]);
    device.queue.submit([enc.finish()]);
    await buf.mapAsync(GPUMapMode.READ);
    const src = new Uint8Array(buf.getMappedRange());
    const out = Buffer.alloc(row * r.height);
    for (let y = 0; y < r.height; ++y) out.set(src.subarray(y * padded, y * padded + row), y * row);
    buf.unmap();
    fs.writeFileSync(path.join(outDir, `${r.name}.bin`), out);
    manifest.push({ name: r.name, format: r.format, width: r.width, height: r.height });
  }
  if (opt.repeat > 0) {
    // Medians are taken by the caller; each frame is submitted and awaited.
    const times = [];
    for (let i = 0; i < opt.repeat; ++i) {
      const t0 = performance.now();
      for (const s of submits) encodeAndSubmit(s);
      await device.queue.onSubmittedWorkDone();
      times.push(performance.now() - t0);
    }
    fs.writeFileSync(path.join(outDir, 'timing.json'), JSON.stringify({ backend: opt.backend, ms: times }));
  }
  const scopeError = await device.popErrorScope();
  if (scopeError) errors.push(scopeError.message);
  fs.writeFileSync(path.join(outDir, 'readback.json'), JSON.stringify({ backend: opt.backend,
    adapter: `${adapter.info.vendor} ${adapter.info.architecture} ${adapter.info.description}`, readback: manifest, errors }, null, 1));
  device.destroy();
  if (errors.length) throw new Error(errors.join('; '));
}

let failed = 0;
for (const t of opt.traces) {
  try {
    await replay(t);
  } catch (e) {
    failed++;
    console.error(`dawn-replay: ${t}: ${e.message}`);
  }
}
process.exit(failed ? 1 : 0);
