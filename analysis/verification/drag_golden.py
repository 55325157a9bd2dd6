#!/usr/bin/python3
"""The golden table of the built-in drag laws: Fhat(eps, Re) at seven points, five decimals.

An implementation independent of fluid/src/drag/ (plain Python, written from each law's
primary source as docs/fluid.md gives it), so that tests/fluid/test_drag.cpp checks the C++
laws against a second reading of the papers. Fhat = F_d / (3 pi mu d eps |u - v|), Re =
rho d eps |u - v| / mu (superficial), phi = 1 - eps; F_d excludes the -V_p grad p part.

usage: drag_golden.py > tests/data/drag_golden.csv   (CTest DragGoldenTableIsCurrent compares)
"""
import math

POINTS = [(0.40, 1), (0.45, 776), (0.50, 100), (0.60, 10), (0.79, 50), (0.81, 50), (0.90, 500)]


def isolated(re, plateau=True):
    """C_D Re / 24 of one sphere (Schiller & Naumann 1933), C_D = 0.44 from Re = 1000."""
    return 0.44 * re / 24.0 if plateau and re >= 1000.0 else 1.0 + 0.15 * re**0.687


def brown_lawler(re):
    """C_D Re / 24 of one sphere, Brown & Lawler, J. Environ. Eng. 129 (2003) 222, eq. 19."""
    return 1.0 + 0.15 * re**0.681 + 0.407 * re * re / (24.0 * (re + 8710.0))


def dallavalle(re):
    return (0.63 + 4.8 / math.sqrt(re)) ** 2


def schiller_naumann(eps, re):
    return isolated(re / eps) / eps  # the particle Reynolds number is interstitial


def ergun(eps, re):  # Ergun, Chem. Eng. Prog. 48 (1952) 89
    phi = 1.0 - eps
    return (150.0 * phi + 1.75 * re) / (18.0 * eps * eps)


def wen_yu(eps, re, plateau=True):  # Wen & Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100
    return isolated(re, plateau) * eps**-3.65


def gidaspow(eps, re):  # Gidaspow, Multiphase Flow and Fluidization (1994)
    return ergun(eps, re) if eps < 0.8 else wen_yu(eps, re)


def gidaspow_cfdem(eps, re):  # as CFDEMcoupling's GidaspowDrag: no C_D plateau
    return ergun(eps, re) if eps < 0.8 else wen_yu(eps, re, plateau=False)


def di_felice_form(eps, re, chi):
    return dallavalle(re) * re * eps**-chi / 24.0


def di_felice(eps, re):  # Di Felice, Int. J. Multiphase Flow 20 (1994) 153
    return di_felice_form(eps, re, 3.7 - 0.65 * math.exp(-((1.5 - math.log10(re)) ** 2) / 2.0))


def rong(eps, re):  # Rong, Dong & Yu, Chem. Eng. Sci. 99 (2013) 44
    chi = 2.65 * (eps + 1.0) - (5.3 - 3.5 * eps) * eps * eps * math.exp(-((1.5 - math.log10(re)) ** 2) / 2.0)
    return di_felice_form(eps, re, chi)


def koch_hill(eps, re):  # Hill, Koch & Ladd, J. Fluid Mech. 448 (2001) 213, 243
    phi = 1.0 - eps
    if phi < 0.4:
        f0 = (1.0 + 3.0 * math.sqrt(phi / 2.0) + 135.0 / 64.0 * phi * math.log(phi) + 16.14 * phi) / (
            1.0 + 0.681 * phi - 8.48 * phi**2 + 8.16 * phi**3)
    else:
        f0 = 10.0 * phi / eps**3
    f3 = 0.0673 + 0.212 * phi + 0.0232 / eps**5
    return eps * (f0 + 0.5 * f3 * re)  # Re of the diameter: half of the paper's radius-based one


def beetstra_viscous(eps):
    phi = 1.0 - eps
    return 10.0 * phi / eps**2 + eps**2 * (1.0 + 1.5 * math.sqrt(phi))


def beetstra(eps, re):  # Beetstra, van der Hoef & Kuipers, AIChE J. 53 (2007) 489
    phi = 1.0 - eps
    inertial = (0.413 * re / (24.0 * eps**2) * (1.0 / eps + 3.0 * phi * eps + 8.4 * re**-0.343)
                / (1.0 + 10.0 ** (3.0 * phi) * re ** (-(1.0 + 4.0 * phi) / 2.0)))
    return beetstra_viscous(eps) + inertial


def tang(eps, re):  # Tang et al., AIChE J. 61 (2015) 688
    phi = 1.0 - eps
    return beetstra_viscous(eps) + re * (0.11 * phi * (1.0 + phi) - 0.00456 / eps**4
                                         + (0.169 * eps + 0.0644 / eps**4) * re**-0.343)


def tenneti(eps, re):  # Tenneti, Garg & Subramaniam, Int. J. Multiphase Flow 37 (2011) 1072
    phi = 1.0 - eps
    f = (isolated(re) / eps**3 + 5.81 * phi / eps**3 + 0.48 * phi ** (1.0 / 3.0) / eps**4
         + phi**3 * re * (0.95 + 0.61 * phi**3 / eps**2))
    return eps * f  # pellet's convention: Fhat = eps F(paper)


def richardson_zaki(eps, re, n=2.39):  # Richardson & Zaki, Trans. IChemE 32 (1954) 35
    return eps ** (1.0 - n) * brown_lawler(re * eps**-n)


LAWS = [schiller_naumann, ergun, wen_yu, gidaspow, di_felice, richardson_zaki, rong, gidaspow_cfdem, koch_hill,
        beetstra, tang, tenneti]


def main():
    print("# Fhat(eps, Re) of each built-in drag law, five decimals, printed by")
    print("# analysis/verification/drag_golden.py: an implementation independent of fluid/src/drag/,")
    print("# from each law's primary source (docs/fluid.md); CTest DragGoldenTableIsCurrent keeps this")
    print("# file equal to the script's output. Columns: eps:Re.")
    print("law," + ",".join(f"{e:.2f}:{r}" for e, r in POINTS))
    for law in LAWS:
        print(law.__name__ + "," + ",".join(f"{law(e, r):.5f}" for e, r in POINTS))


if __name__ == "__main__":
    main()
