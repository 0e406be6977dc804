export { default as project } from '../../static/example/project.json?raw';
export { default as ts } from '../../static/example/ts.csv?raw';
export { default as incl } from '../../static/example/incl.csv?raw';
