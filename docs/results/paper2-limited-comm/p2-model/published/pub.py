"""Runs the published code (swarm_rl_manousos.py of manouslinard/multiagent-exploration at
3f6895d, move_voronoi_coverage) on the mazes, starts and initial goals that p2_dump writes,
and prints each run's rounds, cost and comm_cost beside the p2 model's:

    cargo run --release -p mazeswarm-sim --example p2_dump -- cu_bso 30 0.15 2 0 500 > runs.jsonl
    SWARM_PY=path/to/swarm_rl_manousos.py python pub.py cu_bso < runs.jsonl > pairs.jsonl

Needs numpy only (the file's other imports are stubbed). For cu_bso the cost matrix is one
breadth-first search from each group entry instead of one wavefront from each unknown cell:
the same distances (the grid is undirected), about 3 s of CPU a 31x31 run instead of minutes;
`pub.py cu_bso orig` keeps the published one."""
import sys, types, json, time, collections
import numpy as np
for name in ['matplotlib', 'matplotlib.pyplot', 'matplotlib.colors', 'pandas', 'IPython', 'scipy', 'scipy.spatial',
             'scipy.spatial.distance', 'PIL', 'scipy.stats', 'sklearn', 'sklearn.preprocessing']:
    sys.modules[name] = types.ModuleType(name)
sys.modules['IPython'].get_ipython = lambda: None
sys.modules['scipy.spatial.distance'].cdist = None
sys.modules['PIL'].Image = None
sys.modules['scipy.stats'].norm = None
sys.modules['sklearn.preprocessing'].MinMaxScaler = None
sys.modules['matplotlib'].pyplot = sys.modules['matplotlib.pyplot']
sys.modules['matplotlib.colors'].ListedColormap = None
sys.modules['matplotlib.colors'].Normalize = None
import os
src = open(os.environ.get('SWARM_PY', 'swarm_rl_manousos.py')).read()
src = src[:src.index('"""Running the experiments:"""')]
pub = types.ModuleType('pub')
exec(compile(src, 'swarm_rl_manousos.py', 'exec'), pub.__dict__)

def bfs_from(grid, start):
    rows, cols = grid.shape
    dist = np.full((rows, cols), np.inf)
    dist[start] = 0
    q = collections.deque([start])
    g = grid.tolist()
    d = dist.tolist()
    while q:
        x, y = q.popleft()
        for dx, dy in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            nx, ny = x + dx, y + dy
            if 0 <= nx < rows and 0 <= ny < cols and g[nx][ny] == 0 and d[nx][ny] > d[x][y] + 1:
                d[nx][ny] = d[x][y] + 1
                q.append((nx, ny))
    return np.array(d)

ORIG = pub.compute_bso_cost_matrix
def fast_bso_cost_matrix(agents, frontiers, explored_stage):
    # The same distances: the wavefront from each frontier on this grid (agents and unknown
    # passable) is symmetric, so one search from each agent gives every entry.
    grid = np.where(explored_stage == 2, 0, explored_stage)
    grid = np.where(grid == -1, 0, grid)
    cost = np.full((len(agents), len(frontiers)), np.inf)
    fr = tuple(np.asarray(frontiers).T) if len(frontiers) else None
    for i, a in enumerate(agents):
        d = bfs_from(grid, (a.x, a.y))
        if fr is not None:
            cost[i] = d[fr]
    return cost

def main():
    algo = sys.argv[1]
    check = len(sys.argv) > 2 and sys.argv[2] == 'orig'
    if algo == 'cu_bso' and not check:
        pub.compute_bso_cost_matrix = fast_bso_cost_matrix
    for line in sys.stdin:
        d = json.loads(line)
        grid = np.array([[0 if ch == '.' else 1 for ch in row] for row in d['maze']])
        agents = [pub.Agent(tuple(s), tuple(g), grid, 2) for s, g in zip(d['starts'], d['goals'])]
        t0 = time.process_time()
        import io, contextlib
        with contextlib.redirect_stdout(io.StringIO()):
            res = pub.move_voronoi_coverage(grid, agents, 1.0, debug=False, algo=algo)
        quality, rounds, _, _, cost, _, comm = res
        print(json.dumps({'run': d['run'], 'rounds': rounds, 'cost': int(cost), 'comm_cost': int(comm),
                          'quality': float(quality), 'ours': [d['rounds'], d['cost'], d['comm_cost']],
                          'same': [rounds, int(cost), int(comm)] == [d['rounds'], d['cost'], d['comm_cost']],
                          'cpu_s': round(time.process_time() - t0, 2)}), flush=True)
main()
