// Shared body of every testbench: reads the vector file, gives each vector's fields, checks
// outputs bit for bit (4-state: an X or Z output is a mismatch) and ends with the line
// "N passed, M failed" and $fatal on any mismatch.
//
// The including module (a bench `footprint vectors` writes, tb_<file>.v) declares, before
// `include "tb_common.vh"`:
//   parameter WB, NVEC (vector count, from the manifest: never an X sentinel), VECTORS (path),
//   LABEL (the name of its closing line: VECTORS, or VECTORS@<module> for a second bench of a file)
//   localparam NF (fields per vector: its header fields_<file>.vh)
// and then, per vector i: drives its inputs from w(k) / word(k), waits #1, calls
// check("name", k, actual) for every output field, and next_vector; at the end report.
// STANDALONE = 0 runs the testbench inside a suite (tb_vectors.v, hdl-tests/run): report
// then raises done (and ok if every vector passed) instead of ending the simulation, and a
// failure is only its closing line (no $fatal).

parameter STANDALONE = 1;
reg done = 0;
reg ok = 0;

reg [63:0] mem [0:NVEC*NF-1];
integer i;
integer passed = 0;
integer failed = 0;
integer bad = 0;
integer shown = 0;

// Field k of vector i: as a WB-bit word, a 32-bit exponent, or the whole 64-bit word.
function [WB-1:0] w;
    input integer k;
    w = mem[i*NF+k][WB-1:0];
endfunction
function [31:0] e;
    input integer k;
    e = mem[i*NF+k][31:0];
endfunction
function [63:0] word;
    input integer k;
    word = mem[i*NF+k];
endfunction

// Compares output field k (its width from the expected word's field: the caller passes the
// actual value at that width, zero-extended to 64 bits).
task check;
    input [8*16-1:0] name;
    input integer k;
    input [63:0] actual;
    begin
        if (actual !== mem[i*NF+k]) begin
            bad = bad + 1;
            if (shown < 20) begin
                $display("MISMATCH vector %0d field %0d (%0s): expected %h, got %h", i, k, name,
                         mem[i*NF+k], actual);
                shown = shown + 1;
            end
        end
    end
endtask

task next_vector;
    begin
        if (bad != 0) failed = failed + 1;
        else passed = passed + 1;
        bad = 0;
    end
endtask

task load_vectors;
    begin
        $readmemh(VECTORS, mem);
    end
endtask

task report;
    begin
        $display("%0s: %0d passed, %0d failed", LABEL, passed, failed);
        // In a suite a $fatal would end every other testbench before its report (each then
        // counted as wholly failed): there the closing line is the verdict hdl-tests/run reads.
        if (STANDALONE && (failed != 0 || passed != NVEC))
            $fatal(1, "%0s: %0d of %0d vectors failed", LABEL, failed, NVEC);
        ok = failed == 0 && passed == NVEC;
        done = 1;
        if (STANDALONE) $finish;
    end
endtask
