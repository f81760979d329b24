// The studio page is built by the project's CMake build (target `web`) into <build>/web:
//   node node_modules/vite/bin/vite.js build --outDir <build>/web
// Relative asset URLs, so the page works from any folder `think2sing serve` finds it in.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 1024,
    sourcemap: false,
  },
});
