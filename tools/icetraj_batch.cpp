// placeholder until the campaign driver lands
int main() { return 0; }
