"""Ball and juggler counts of jugglinglab-siteswaps.tsv, worked out independently of the
library: Juggling Lab's grammar (SiteswapParser.jj in jkboyce/jugglinglab) read by a
small recursive parser, and the number of balls taken as the total thrown value over
the beats (a synchronous pair is 2 beats, 1 with '!'; a multiplex counts every throw;
a passing group sums every juggler's throws over one juggler's beats; '(..^n)' repeats;
'*' doubles both, which leaves the ratio). Outside '< | >' a 'p' is the value 25, as
Juggling Lab reads it.

Usage: python3 make_jugglinglab_siteswaps.py jugglinglab-siteswaps.tsv
rewrites the balls and jugglers columns in place (comment lines are kept)."""
import sys
from fractions import Fraction


def val(c):
    if c.isdigit(): return int(c)
    if c.islower(): return int(c,36)
    return None
class P:
    def __init__(s,t): s.t=t; s.i=0
    def peek(s):
        while s.i<len(s.t) and s.t[s.i] in ' \t\r\n': s.i+=1
        return s.t[s.i] if s.i<len(s.t) else None
    def raw(s): return s.t[s.i] if s.i<len(s.t) else None
def single(p, passing):
    c=p.peek()
    if c=='{':
        p.i+=1; j=p.t.index('}',p.i); v=int(p.t[p.i:j].strip()); p.i=j+1
    else:
        v=val(c); assert v is not None, (p.t,p.i); p.i+=1
    if p.raw()=='x': p.i+=1
    if passing and p.raw()=='p':
        p.i+=1
        while p.raw() and p.raw().isdigit(): p.i+=1
    while p.raw() and p.raw().isupper() and (p.raw() not in 'LR' or p.t[p.i-1].isupper()): p.i+=1
    if p.raw()=='/': p.i+=1
    return v
def multi(p, passing):
    if p.peek()=='[':
        p.i+=1; s=0
        while p.peek()!=']': s+=single(p,passing)
        p.i+=1; return s
    return single(p,passing)
def seq(p, passing, stop):
    # returns (sum, beats)
    s=0; b=0
    while True:
        c=p.peek()
        if c is None or c in stop: return s,b
        if c in 'RL': p.i+=1; continue
        if c=='(' :
            # paired throw or grouped pattern
            save=p.i
            try:
                p.i+=1; a=multi(p,passing); assert p.peek()==','; p.i+=1; a+=multi(p,passing); assert p.peek()==')'; p.i+=1
                s+=a; b+=2
                if p.peek()=='!': p.i+=1; b-=1
                continue
            except Exception:
                p.i=save
            if passing: raise ValueError('group in passing')
            return s,b
        s+=multi(p,passing); b+=1
def pattern(p, stop=''):
    s=0; b=0
    while True:
        c=p.peek()
        if c is None or c in stop: break
        if c=='*': p.i+=1; continue
        if c=='<':
            p.i+=1; tot=0; beats=None
            while True:
                a,bb=seq(p,True,'|>'); tot+=a
                assert beats in (None,bb); beats=bb
                c=p.peek(); p.i+=1
                if c=='>': break
            s+=tot; b+=beats; continue
        if c=='(':
            # grouped pattern? try paired first via seq
            save=p.i
            a,bb=seq(p,False,'<*^)')
            if p.i!=save: s+=a; b+=bb; continue
            p.i+=1; a,bb=pattern(p,'^)'); n=1
            if p.peek()=='^':
                p.i+=1; j=p.i
                while p.raw().isdigit(): p.i+=1
                n=int(p.t[j:p.i])
            assert p.peek()==')'; p.i+=1
            s+=a*n; b+=bb*n; continue
        a,bb=seq(p,False,'<*^)')
        assert p.i>0
        s+=a; b+=bb
    return s,b


def jugglers(t):
    if '<' not in t:
        return 1
    g = t[t.index('<') + 1:t.index('>')]
    return g.count('|') + 1


def main(path):
    lines = open(path, encoding='utf-8').read().split('\n')
    out = []
    for line in lines:
        if not line or line.startswith('#') or line.startswith('pattern\t'):
            out.append(line)
            continue
        f = line.split('\t')
        p = P(f[0])
        s, b = pattern(p)
        assert p.peek() is None, f[0]
        balls = Fraction(s, b)
        f[2] = str(balls) if balls.denominator == 1 else '-'
        f[3] = str(jugglers(f[0]))
        out.append('\t'.join(f))
    open(path, 'w', encoding='utf-8').write('\n'.join(out))


if __name__ == '__main__':
    main(sys.argv[1])
