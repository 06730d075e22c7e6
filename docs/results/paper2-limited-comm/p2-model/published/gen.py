"""Mazes, starts and goals drawn by the published code's own create_maze and generate_agents
(as its test_astar draws them), as JSON lines (p2_dump's stdin mode reads them):

    SWARM_PY=path/to/swarm_rl_manousos.py python gen.py 30 0.15 2 1000 7 | grep '^{' > mazes.jsonl
"""
import sys, json, random
sys.argv, args = sys.argv[:1], sys.argv[1:]
import os
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'pub.py')).read().split('def main():')[0])
side, p, n, count, seed = int(args[0]), float(args[1]), int(args[2]), int(args[3]), int(args[4])
random.seed(seed)
for i in range(count):
    maze = pub.create_maze(side, side, p)
    agents = pub.generate_agents(maze, n, 2, True)
    rows = [''.join('.' if v == 0 else '#' for v in row) for row in maze]
    print(json.dumps({'run': i, 'seed': seed * 100000 + i, 'maze': rows,
                      'starts': [[int(a.x), int(a.y)] for a in agents],
                      'goals': [[int(a.goal[0]), int(a.goal[1])] for a in agents]}))
