#!/usr/bin/env python3
"""Runs one tool over the hostile-input corpus (test/corpus, expected.tsv and found.tsv): each
file the tool reads must end in exit status 0 (accepted) or 1 with "<tool>: error:" and a message
naming the file and holding the expected words; never a signal, an abort or a sanitizer report.

    run_tools.py --tool PATH [--corpus DIR]

The tool is recognised by its file name: extract_features and cluster_cloud read the PCDs (and
extract_features the YAML files whose shape is wrong, with a valid PCD), map_tool the maps,
evaluate_trajectory the TUM files, process_bag the bags."""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def entries(corpus):
    for name in ("expected.tsv", "found.tsv"):
        path = os.path.join(corpus, name)
        if not os.path.exists(path):
            continue
        for line in open(path):
            if line.startswith("#") or "\t" not in line:
                continue
            rel, expect = line.rstrip("\n").split("\t", 1)
            ok = expect.startswith("ok")
            words = expect.split(":", 1)[1].split("|") if ":" in expect else []
            yield rel, ok, words


def commands(tool, corpus, rel):
    """The command lines that make `tool` read corpus file `rel` (none if it does not read it)."""
    path = os.path.join(corpus, rel)
    kind = rel.split("/")[0]
    valid_pcd = os.path.join(corpus, "pcd", "valid_binary.pcd")
    valid_tum = os.path.join(corpus, "tum", "valid.txt")
    if tool == "extract_features" and kind == "pcd":
        return [[ "--pcd", path]]
    if tool == "extract_features" and kind == "yaml" and not os.path.basename(rel).startswith("type_"):
        return [["--config", path, "--pcd", valid_pcd]]
    if tool == "cluster_cloud" and kind == "pcd":
        return [["--pcd", path]]
    if tool == "map_tool" and kind == "map":
        return [["info", path], ["export", path, "--format", "json"]]
    if tool == "evaluate_trajectory" and kind == "tum":
        return [["--ref", valid_tum, "--est", path], ["--ref", path, "--est", valid_tum]]
    if tool == "process_bag" and kind == "bag":
        return [["--bag", path]]
    return []


def check(tool_path, tool, args, path, ok, words):
    """The problem with one run, or None."""
    run = subprocess.run([tool_path] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, errors="replace", timeout=300)
    err = run.stderr
    shown = " ".join([tool] + args)
    if any(s in err for s in ("Sanitizer", "runtime error:")):
        return f"{shown}: sanitizer report:\n{err}"
    if run.returncode != (0 if ok else 1):
        return f"{shown}: exit status {run.returncode}, expected {0 if ok else 1}:\n{err}"
    if not ok and (f"{tool}: error:" not in err or path not in err):
        return f"{shown}: no '{tool}: error:' naming the file:\n{err}"
    missing = [w for w in words if w not in err]
    if missing:
        return f"{shown}: stderr lacks {missing}:\n{err}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True, help="the tool's executable")
    parser.add_argument("--corpus", default=HERE)
    args = parser.parse_args()
    tool = os.path.basename(args.tool)
    runs, problems = 0, []
    for rel, ok, words in entries(args.corpus):
        for cmd in commands(tool, args.corpus, rel):
            runs += 1
            problem = check(args.tool, tool, cmd, os.path.join(args.corpus, rel), ok, words)
            if problem:
                problems.append(problem)
    if tool == "evaluate_trajectory":  # a flag with a bad number is named with the type it expects
        valid_tum = os.path.join(args.corpus, "tum", "valid.txt")
        runs += 1
        problem = check(args.tool, tool, ["--ref", valid_tum, "--est", valid_tum, "--max-diff", "1e"],
                        "1e", False, ["--max-diff: expected a number, got '1e'"])
        if problem:
            problems.append(problem)
    for p in problems:
        print(p, file=sys.stderr)
    print(f"run_tools: {tool}: {runs} runs, {len(problems)} failed")
    sys.exit(1 if problems or runs == 0 else 0)


if __name__ == "__main__":
    main()
