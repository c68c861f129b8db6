#!/usr/bin/python3
"""Plots of `carbody ride FILE --out DIR [--speeds A:B:S]`.

Usage: tools/plot_ride.py DIR [DIR2 ...] [--labels L1,L2,...] [--speed V] [--png-dir PNGDIR]

Reads DIR/ride.csv (speed_kmh,position,rms_acceleration,wz,n_mv) and DIR/ride_psd.csv
(frequency_hz, then one column per position and speed: <position>_<speed>kmh); writes in PNGDIR
(default: the first DIR):
  ride_psd.png    floor acceleration PSD [(m/s^2)^2/Hz] at centre and above the bogies, at speed V
                  (default: the highest speed in the first DIR); one line style per DIR
  ride_wz.png     Sperling Wz vs speed per position, one line style per DIR (several DIRs compare
                  vehicle variants: the seed paper's study of equipment position and tuning)
  ride_nmv.png    EN 12299 vertical comfort term n_mv vs speed
Needs Debian's python3-matplotlib (apt-get install python3-matplotlib); run with /usr/bin/python3.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = ["-", "--", ":", "-."]
COLOURS = {"centre": "tab:red", "bogie1": "tab:blue", "bogie2": "tab:green"}


def read_ride(directory):
    """ride.csv -> {position: [(speed, rms, wz, n_mv), ...]} sorted by speed."""
    table = {}
    with open(os.path.join(directory, "ride.csv"), newline="") as handle:
        for row in csv.DictReader(handle):
            table.setdefault(row["position"], []).append(
                (float(row["speed_kmh"]), float(row["rms_acceleration"]), float(row["wz"]), float(row["n_mv"])))
    for rows in table.values():
        rows.sort()
    return table


def read_psd(directory):
    """ride_psd.csv -> (frequencies, {column name: values})."""
    with open(os.path.join(directory, "ride_psd.csv"), newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    frequencies = [float(row[0]) for row in body]
    columns = {name: [float(row[i]) for row in body] for i, name in enumerate(header) if i > 0}
    return frequencies, columns


def speed_key(speed):
    """The column suffix the C++ writer uses for a speed (default stream formatting)."""
    text = ("%.6g" % speed)
    return text + "kmh"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", nargs="+")
    parser.add_argument("--labels", default="")
    parser.add_argument("--speed", type=float, default=None)
    parser.add_argument("--png-dir", default=None)
    args = parser.parse_args()
    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(d)) for d in args.dirs]
    if len(labels) != len(args.dirs):
        parser.error("--labels needs one label per DIR")
    out = args.png_dir or args.dirs[0]
    os.makedirs(out, exist_ok=True)
    rides = [read_ride(d) for d in args.dirs]
    speed = args.speed
    if speed is None:
        speed = max(s for rows in rides[0].values() for (s, _, _, _) in rows)

    figure, axes = plt.subplots(figsize=(8, 5))
    for index, directory in enumerate(args.dirs):
        frequencies, columns = read_psd(directory)
        for position, colour in COLOURS.items():
            name = position + "_" + speed_key(speed)
            if name in columns:
                axes.semilogy(frequencies, columns[name], STYLES[index % 4], color=colour,
                              label="%s, %s" % (position, labels[index]))
    axes.set_xlabel("frequency [Hz]")
    axes.set_ylabel("floor acceleration PSD [(m/s$^2$)$^2$/Hz]")
    axes.set_title("Vertical floor acceleration at %.0f km/h" % speed)
    axes.set_xlim(0, 25)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(os.path.join(out, "ride_psd.png"), dpi=110)
    plt.close(figure)

    for column, name, ylabel in ((2, "ride_wz.png", "Sperling Wz (vertical)"),
                                 (3, "ride_nmv.png", "EN 12299 n_mv (vertical Wb term)")):
        figure, axes = plt.subplots(figsize=(7, 4.5))
        for index, ride in enumerate(rides):
            for position, rows in sorted(ride.items()):
                axes.plot([r[0] for r in rows], [r[column] for r in rows], STYLES[index % 4] + "o",
                          color=COLOURS.get(position, "k"), markersize=3, label="%s, %s" % (position, labels[index]))
        axes.set_xlabel("speed [km/h]")
        axes.set_ylabel(ylabel)
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
        figure.tight_layout()
        figure.savefig(os.path.join(out, name), dpi=110)
        plt.close(figure)
    print("wrote %s/ride_psd.png, ride_wz.png, ride_nmv.png" % out)


if __name__ == "__main__":
    main()
