#!/usr/bin/python3
"""The reference GP fit for `ebba regress --model exact`: scikit-learn's GaussianProcessRegressor
on exactly the rows `ebba regress --write-folds` names, scaled and centred as EBBA does, with the
kernel of thesis eq. 6.2 (sigma_f^2 exp(-|x - x'|^2 / (2 l^2)) + sigma_n^2, one shared l).

  tools/gp_reference.py --data FILE.csv --inputs N --folds FOLDS.csv [--fold 0] [--restarts 0]

Prints one JSON object: the log marginal likelihood of the fitted kernel on the training rows
(summed over the outputs, as EBBA reports it), the hyperparameters in EBBA's terms, and the test
MSE on [0, 1]-scaled outputs. Needs the Debian package python3-sklearn, hence /usr/bin/python3; tools/measure.sh runs it.
"""
import argparse
import csv
import json
import sys
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--inputs", type=int, required=True)
    ap.add_argument("--folds", required=True, help="row,fold CSV of ebba regress --write-folds")
    ap.add_argument("--fold", type=int, default=0)
    ap.add_argument("--restarts", type=int, default=0)
    a = ap.parse_args()
    try:
        import numpy as np
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    except ImportError as e:
        sys.exit("gp_reference.py: %s (install the Debian package python3-sklearn)" % e)

    data = np.loadtxt(a.data, delimiter=",", ndmin=2)
    with open(a.folds, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != ["row", "fold"]:
        sys.exit("%s:1: expected the header 'row,fold' (ebba regress --write-folds)" % a.folds)
    fold = np.full(data.shape[0], -1, dtype=int)
    for line, r in enumerate(rows[1:], start=2):
        if len(r) != 2 or not r[0].isdigit() or not r[1].isdigit() or int(r[0]) >= len(fold):
            sys.exit("%s:%d: expected row,fold with a row of the data" % (a.folds, line))
        fold[int(r[0])] = int(r[1])
    if (fold < 0).any():
        sys.exit("%s: not every row of %s has a fold" % (a.folds, a.data))
    # Min-max scaling of every column over all rows (adaptation/regression_eval.cpp MinMaxScaler).
    lo, hi = data.min(axis=0), data.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    scaled = np.where(hi > lo, (data - lo) / span, 0.0)
    n = a.inputs
    train, test = scaled[fold != a.fold], scaled[fold == a.fold]
    xtr, ytr, xte, yte = train[:, :n], train[:, n:], test[:, :n], test[:, n:]
    mean = ytr.mean(axis=0)
    # EBBA's start values: sigma_f 1, l 1, sigma_n 0.05.
    kernel = ConstantKernel(1.0, (1e-6, 1e6)) * RBF(1.0, (1e-2, 1e3)) + WhiteKernel(
        0.05 ** 2, (1e-6, 1e2))
    gp = GaussianProcessRegressor(kernel=kernel, normalize_y=False, alpha=0.0,
                                  n_restarts_optimizer=a.restarts, random_state=0)
    t0 = time.time()
    gp.fit(xtr, ytr - mean)
    fit_s = time.time() - t0
    pred = gp.predict(xte) + mean
    k = gp.kernel_
    sigma_f = float(np.sqrt(k.k1.k1.constant_value))
    length = float(k.k1.k2.length_scale)
    sigma_n = float(np.sqrt(k.k2.noise_level))
    print(json.dumps({
        "tool": "scikit-learn GaussianProcessRegressor (L-BFGS-B)",
        "data": a.data, "fold": a.fold, "n_train": int(len(xtr)), "n_test": int(len(xte)),
        "log_marginal_likelihood": float(gp.log_marginal_likelihood_value_),
        "hyper": {"signal_std": sigma_f, "noise_std": sigma_n, "lengthscale": length},
        "mse01": float(((pred - yte) ** 2).mean()),
        "fit_s": fit_s,
    }, indent=2))


if __name__ == "__main__":
    main()
