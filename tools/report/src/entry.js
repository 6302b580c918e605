// Entry of the report bundle: three.js (ES modules since r160) with OrbitControls, uPlot and
// the page's own code, bundled by esbuild into one classic script that report.html inlines.
// The page code starts as soon as the script runs (it is the last element of <body>).
import { startReport } from './report.js';

startReport();
